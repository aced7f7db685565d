cmake_minimum_required(VERSION 3.22)
project(scribesph VERSION 0.1.0 LANGUAGES CXX)

# Release by default: the solver is useless at -O0.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SCRIBESPH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SCRIBESPH_NATIVE "Optimise for the build machine's CPU (-march=native)" OFF)
option(SCRIBESPH_BUILD_TESTS "Build the test suite" ON)
option(SCRIBESPH_BUILD_BENCH "Build the benchmarks" ON)
option(SCRIBESPH_BUILD_FUZZ "Build the libFuzzer targets in fuzz/ (clang; see scripts/fuzz.sh)" OFF)
# The CUDA backend (src/gpu/*.cu, docs/gpu.md): AUTO builds it when CMake finds nvcc, ON insists,
# OFF never does. Without it the build is the CPU build, unchanged, and `run --device gpu` refuses.
set(SCRIBESPH_CUDA AUTO CACHE STRING "Build the CUDA backend: AUTO (when nvcc is found), ON, OFF")
set_property(CACHE SCRIBESPH_CUDA PROPERTY STRINGS AUTO ON OFF)
set(SCRIBESPH_WITH_CUDA OFF)
if(NOT SCRIBESPH_CUDA STREQUAL "OFF")
  include(CheckLanguage)
  check_language(CUDA)
  if(CMAKE_CUDA_COMPILER)
    # A100 (sm_80) and H100 (sm_90) by default; -DCMAKE_CUDA_ARCHITECTURES=... for others.
    if(NOT DEFINED CMAKE_CUDA_ARCHITECTURES)
      set(CMAKE_CUDA_ARCHITECTURES 80 90)
    endif()
    enable_language(CUDA)
    find_package(CUDAToolkit REQUIRED)
    # C++20 as the host code (the shared headers use it). CMake 3.25 does not know nvcc 13's
    # dialect flag; nvcc has had -std=c++20 since CUDA 12.
    if(NOT CMAKE_CUDA20_STANDARD_COMPILE_OPTION)
      set(CMAKE_CUDA20_STANDARD_COMPILE_OPTION "-std=c++20")
      set(CMAKE_CUDA20_EXTENSION_COMPILE_OPTION "-std=c++20")
      list(APPEND CMAKE_CUDA_COMPILE_FEATURES cuda_std_20)
    endif()
    set(CMAKE_CUDA_STANDARD 20)
    set(CMAKE_CUDA_STANDARD_REQUIRED ON)
    set(CMAKE_CUDA_EXTENSIONS OFF)
    set(SCRIBESPH_WITH_CUDA ON)
    message(STATUS "scribesph: CUDA backend with ${CMAKE_CUDA_COMPILER} for architectures ${CMAKE_CUDA_ARCHITECTURES}")
  elseif(SCRIBESPH_CUDA STREQUAL "ON")
    message(FATAL_ERROR "SCRIBESPH_CUDA=ON, but CMake found no CUDA compiler (put nvcc on PATH or set CMAKE_CUDA_COMPILER)")
  else()
    message(STATUS "scribesph: no CUDA compiler found, building without the CUDA backend")
  endif()
endif()

find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(fmt REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(tomlplusplus REQUIRED)
# MPI is optional (docs/mpi.md): with it `mpirun -np N scribesph run` spreads a run over N
# processes; without it (or with -DCMAKE_DISABLE_FIND_PACKAGE_MPI=ON) the program is the same
# serial one and the MPI test says it is skipped.
find_package(MPI COMPONENTS CXX)
# NLopt's derivative-free optimisers drive `scribesph calibrate` (docs/dependencies.md). Debian's
# libnlopt-dev ships a CMake package; pkg-config is the fallback for other layouts.
find_package(NLopt CONFIG QUIET)
if(NOT NLopt_FOUND)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt)
  add_library(NLopt::nlopt ALIAS PkgConfig::NLOPT)
endif()

# The host compiler's flags, for C++ sources only (nvcc takes its own below).
add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-Wall> $<$<COMPILE_LANGUAGE:CXX>:-Wextra> $<$<COMPILE_LANGUAGE:CXX>:-Wpedantic>)
# No errno from sqrt/exp: lets the compiler inline sqrt in the pair loops (results are unchanged).
add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-fno-math-errno>)
# No fused multiply-add unless written: the pair loops are compiled for SSE2, AVX2 and AVX-512 and
# chosen at run time (src/sph/pair_sums.hpp); without contraction all of them, and -march=native,
# round alike, so a run gives the same bits on any x86-64 CPU.
add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-ffp-contract=off>)
if(SCRIBESPH_WITH_CUDA)
  # The same for the device: no FMA contraction (--fmad=false), so the shared physics does the
  # host's IEEE operations; IEEE division and square root are nvcc's defaults. The host side of
  # .cu files gets the host flags through -Xcompiler.
  add_compile_options("$<$<COMPILE_LANGUAGE:CUDA>:--fmad=false;--extended-lambda;--expt-relaxed-constexpr>"
                      "$<$<COMPILE_LANGUAGE:CUDA>:-Xcompiler=-Wall,-Wextra,-fno-math-errno,-ffp-contract=off>")
endif()
if(SCRIBESPH_SANITIZE)
  add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-fsanitize=address,undefined> $<$<COMPILE_LANGUAGE:CXX>:-fno-omit-frame-pointer>
                      $<$<COMPILE_LANGUAGE:CXX>:-fno-sanitize-recover=undefined>)
  add_link_options(-fsanitize=address,undefined)
endif()
if(SCRIBESPH_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SCRIBESPH_BUILD_FUZZ needs clang (CXX=clang++): libFuzzer is part of clang")
  endif()
  # Coverage for the fuzzer in the library too; ASan and UBSan turn silent memory errors into crashes.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(SCRIBESPH_NATIVE)
  add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-march=native>)
endif()

# The version string reported by `scribesph --version` and recorded in summary.json: git describe of
# the tree being built, refreshed at every build (cmake/build_info.cmake).
find_package(Git QUIET)
set(SCRIBESPH_BUILD_INFO_ARGS
    -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUTPUT=${CMAKE_BINARY_DIR}/generated/build_info.hpp
    -DGIT_EXECUTABLE=${GIT_EXECUTABLE} -DPROJECT_VERSION=${PROJECT_VERSION} -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
    "-DCOMPILER=${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}")
execute_process(COMMAND ${CMAKE_COMMAND} ${SCRIBESPH_BUILD_INFO_ARGS} -P ${CMAKE_SOURCE_DIR}/cmake/build_info.cmake)
add_custom_target(scribesph_build_info
                  COMMAND ${CMAKE_COMMAND} ${SCRIBESPH_BUILD_INFO_ARGS} -P ${CMAKE_SOURCE_DIR}/cmake/build_info.cmake
                  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/build_info.hpp
                  COMMENT "scribesph version from git describe")

# The library: every source under src/ except the command-line front end. An OBJECT library so that
# the self-registering commands (src/app/cmd_*.cpp) and verification problems (src/verify/) are never
# dropped by the linker. (The material models are a compile-time list, src/material/model_list.hpp.)
file(GLOB_RECURSE SCRIBESPH_SOURCES CONFIGURE_DEPENDS src/*.cpp)
list(FILTER SCRIBESPH_SOURCES EXCLUDE REGEX "/src/app/main\\.cpp$")
# parallel::Comm over MPI, or as one process without it.
if(MPI_CXX_FOUND)
  list(FILTER SCRIBESPH_SOURCES EXCLUDE REGEX "/src/parallel/comm_serial\\.cpp$")
else()
  list(FILTER SCRIBESPH_SOURCES EXCLUDE REGEX "/src/parallel/comm_mpi\\.cpp$")
endif()
add_library(scribesph_lib OBJECT ${SCRIBESPH_SOURCES})
add_dependencies(scribesph_lib scribesph_build_info)
target_include_directories(scribesph_lib PUBLIC src ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(scribesph_lib PUBLIC OpenMP::OpenMP_CXX fmt::fmt nlohmann_json::nlohmann_json
                                           tomlplusplus::tomlplusplus CLI11::CLI11 NLopt::nlopt)
target_compile_definitions(scribesph_lib PUBLIC SCRIBESPH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
if(SCRIBESPH_WITH_CUDA)
  file(GLOB_RECURSE SCRIBESPH_CUDA_SOURCES CONFIGURE_DEPENDS src/*.cu)
  target_sources(scribesph_lib PRIVATE ${SCRIBESPH_CUDA_SOURCES})
  target_compile_definitions(scribesph_lib PUBLIC SCRIBESPH_WITH_CUDA=1)
  target_link_libraries(scribesph_lib PUBLIC CUDA::cudart_static)
endif()
if(MPI_CXX_FOUND)
  target_link_libraries(scribesph_lib PUBLIC MPI::MPI_CXX)
  target_compile_definitions(scribesph_lib PUBLIC SCRIBESPH_MPI=1)
endif()

add_executable(scribesph src/app/main.cpp)
target_link_libraries(scribesph PRIVATE scribesph_lib)

if(SCRIBESPH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SCRIBESPH_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(SCRIBESPH_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
