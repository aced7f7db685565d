# One GoogleTest executable with every tests/**/*.cpp, plus the Python checks in tests/python that
# read our outputs with independent readers (meshio for VTU).
find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB_RECURSE SCRIBESPH_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(scribesph_tests ${SCRIBESPH_TEST_SOURCES})
target_link_libraries(scribesph_tests PRIVATE scribesph_lib GTest::gtest GTest::gtest_main)
target_include_directories(scribesph_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# Tests that drive the command line find the binary and the source tree through these.
target_compile_definitions(scribesph_tests PRIVATE
  SCRIBESPH_BINARY="$<TARGET_FILE:scribesph>"
  SCRIBESPH_PYTHON="/usr/bin/python3")
add_dependencies(scribesph_tests scribesph)
# The restart test with a grain runs once the grain contact is implemented (it is an interface only
# until then); the others need nothing.
if(EXISTS ${CMAKE_SOURCE_DIR}/src/contact/grain_contact.cpp AND EXISTS ${CMAKE_SOURCE_DIR}/src/setup/grain.cpp)
  target_compile_definitions(scribesph_tests PRIVATE SCRIBESPH_HAVE_GRAIN_CONTACT=1)
endif()
# One thread per test process: ctest runs tests side by side, and OpenMP threads that outnumber the
# cores spin in barriers. The thread-count tests set their own counts.
# A Debug build under the sanitizers runs 10-20 times slower than Release (the cantilever test: 40 s
# against more than 600 s), so it gets a longer limit per test.
set(SCRIBESPH_TEST_TIMEOUT 600)
if(SCRIBESPH_SANITIZE)
  set(SCRIBESPH_TEST_TIMEOUT 3000)
endif()
gtest_discover_tests(scribesph_tests DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT ${SCRIBESPH_TEST_TIMEOUT} ENVIRONMENT "OMP_NUM_THREADS=1")

# The verification problems as the installed binary runs them (docs/verify.md): the quick variants,
# one thread beside the other tests (the thread-count problems set their own counts). Hertz, Coulomb,
# the P-wave speed, the momentum balance with a grain and the thread determinism run only here; the
# cheaper problems also run as GoogleTest tests through the same functions, and the cantilever's
# finer (full) variant runs as SolverVerification.CantileverFirstModePeriod.
add_test(NAME verify.quick
         COMMAND scribesph verify --quick --threads 1 --out ${CMAKE_CURRENT_BINARY_DIR}/verify-quick)
set_tests_properties(verify.quick PROPERTIES TIMEOUT ${SCRIBESPH_TEST_TIMEOUT})

# No function in src/ longer than 80 lines (STYLE.md: a function fits a screen), the JH-2 point
# update excepted (material/jh2_point.hpp says why); it reads the sources only.
add_test(NAME function_length COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/check-function-length.sh ${CMAKE_SOURCE_DIR})

# The folders of src/ include one way, from core up to app (docs/architecture.md, Layers): the script
# reads the sources only, so it needs nothing built.
add_test(NAME layers COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/check-layers.sh WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})

file(GLOB SCRIBESPH_PY_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
foreach(py ${SCRIBESPH_PY_TESTS})
  get_filename_component(name ${py} NAME_WE)
  add_test(NAME python.${name} COMMAND /usr/bin/python3 ${py} $<TARGET_FILE:scribesph>)
  set_tests_properties(python.${name} PROPERTIES TIMEOUT ${SCRIBESPH_TEST_TIMEOUT})
  # The robustness sweep and the depth check run whole studies (13 and 12 scribing runs, 3 and
  # 12 CPU-minutes), two runs at a time beside the other tests.
  if(name STREQUAL "test_robustness" OR name STREQUAL "test_depth_of_cut")
    set_tests_properties(python.${name} PROPERTIES TIMEOUT 1800)
  endif()
endforeach()
# The longest tests first (ctest -j runs in descending COST; a fresh clone has no timings of its
# own yet): seconds measured on the 2-core development machine beside the other tests.
set_tests_properties(python.test_depth_of_cut PROPERTIES COST 400)
set_tests_properties(python.test_robustness PROPERTIES COST 220)
set_tests_properties(python.test_indentation_verification PROPERTIES COST 160)
set_tests_properties(python.test_grain_paths PROPERTIES COST 65)

# The same bits on 2 and 3 MPI ranks as in a serial run, restarts across rank counts, the stop on
# SIGUSR1, the MPI faults, and scripts/slurm-run.sh as a study's runner (docs/mpi.md); about a minute
# and a half. Without MPI they report themselves skipped.
if(MPI_CXX_FOUND)
  add_test(NAME mpi.identity
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/mpi/run_identity.py $<TARGET_FILE:scribesph>
                   ${MPIEXEC_EXECUTABLE})
  add_test(NAME mpi.slurm_runner
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/mpi/slurm_runner.py $<TARGET_FILE:scribesph>
                   ${MPIEXEC_EXECUTABLE} ${PROJECT_SOURCE_DIR})
  set_tests_properties(mpi.identity mpi.slurm_runner PROPERTIES TIMEOUT 1200)
  set_tests_properties(mpi.identity PROPERTIES COST 100)
else()
  foreach(name identity slurm_runner)
    add_test(NAME mpi.${name} COMMAND ${CMAKE_COMMAND} -E echo "mpi.${name}: skipped, built without MPI")
    set_tests_properties(mpi.${name} PROPERTIES SKIP_REGULAR_EXPRESSION "skipped")
  endforeach()
endif()

# The CUDA backend against the CPU solver (tests/gpu_agreement.py): forces of an elastic case to
# 1e-9, the demo's peak and mean F_n to 0.5 %, two GPU runs alike. Skipped (exit 77, "skipped: no
# GPU") where the build has no CUDA backend or the machine no GPU.
add_test(NAME gpu.agreement
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/gpu_agreement.py $<TARGET_FILE:scribesph>
                 ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/gpu-agreement)
set_tests_properties(gpu.agreement PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT ${SCRIBESPH_TEST_TIMEOUT})
