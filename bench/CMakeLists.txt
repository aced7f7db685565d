# Benchmarks: each bench/*.cpp is one executable. Speed is measured here, never asserted in tests.
find_package(benchmark REQUIRED)
file(GLOB SCRIBESPH_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${SCRIBESPH_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE scribesph_lib benchmark::benchmark)
endforeach()
