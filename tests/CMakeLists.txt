find_package(GTest REQUIRED)
include(GoogleTest)

# One gtest executable per library layer, so a layer's tests build and run on
# their own (tests/<layer>/*_test.cpp mirror src/<layer>/*.cpp).
function(posegeo_test_suite layer lib)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*_test.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(${layer}_tests ${sources})
  # common/ for the shared fixtures; the tests root and the project root for the
  # other suites' and the experiments' and fuzzers' private headers ("kinematics/...", "experiments/...").
  target_include_directories(${layer}_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/common ${CMAKE_CURRENT_SOURCE_DIR}
                             ${PROJECT_SOURCE_DIR})
  target_link_libraries(${layer}_tests PRIVATE ${lib} GTest::gtest GTest::gtest_main posegeo_flags)
  target_compile_definitions(${layer}_tests PRIVATE
    POSEGEO_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    POSEGEO_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
    POSEGEO_CLI="$<TARGET_FILE:posegeo_cli>"
    POSEGEO_PYTHON3="/usr/bin/python3")
  posegeo_pch(${layer}_tests <gtest/gtest.h> <Eigen/Dense> <vector> <string>)
  gtest_discover_tests(${layer}_tests WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                       DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

posegeo_test_suite(io posegeo_internal)
posegeo_test_suite(kinematics posegeo_internal)
posegeo_test_suite(dataset posegeo_internal)
posegeo_test_suite(measures posegeo_internal)
posegeo_test_suite(learn posegeo_internal)
posegeo_test_suite(search posegeo_internal)
posegeo_test_suite(experiments posegeo_internal)
posegeo_test_suite(cli posegeo_internal)
if(TARGET cli_tests)
  add_dependencies(cli_tests posegeo_cli)
endif()

# Real BVH files (tests/data/bvh, sources in tests/data/README.md) through `posegeo fk`
# against an independent numpy evaluation (tests/python/bvh_reference.py).
if(EXISTS /usr/bin/python3)
  add_test(NAME bvh_files
           COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(bvh_files PROPERTIES
    ENVIRONMENT "POSEGEO_CLI=$<TARGET_FILE:posegeo_cli>;PYTHONDONTWRITEBYTECODE=1" TIMEOUT 600)
endif()

# Every command's --help against docs/cli.md.
if(EXISTS /usr/bin/python3)
  add_test(NAME cli_docs COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_docs_test.py)
  set_tests_properties(cli_docs PROPERTIES ENVIRONMENT "POSEGEO_CLI=$<TARGET_FILE:posegeo_cli>" TIMEOUT 120)
endif()

# Journeys through the CLI (tests/journeys): a file posegeo writes measures like its
# source. `ctest -L journeys`.
if(EXISTS /usr/bin/python3)
  add_test(NAME journeys_written_files
           COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/journeys
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(journeys_written_files PROPERTIES LABELS journeys TIMEOUT 600
    ENVIRONMENT "POSEGEO_CLI=$<TARGET_FILE:posegeo_cli>;PYTHONDONTWRITEBYTECODE=1")
endif()

# posegeo matrix/knn under mpirun (POSEGEO_MPI): the single process's bytes for 1-3
# ranks on loopback, a bad file on one rank, a rank killed mid-run (tests/mpi). As
# root, Open MPI wants the two OMPI_ALLOW_RUN_AS_ROOT variables. `ctest -L mpi`.
if(POSEGEO_MPI AND EXISTS /usr/bin/python3)
  foreach(case matrix_angle matrix_geodesic_approx matrix_geodesic knn_graph knn_query symlink_and_device_outputs bad_input_one_rank
               kill_one_rank)
    add_test(NAME mpi_${case} COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/mpi/mpi_cli_test.py ${case})
    set_tests_properties(mpi_${case} PROPERTIES LABELS mpi TIMEOUT 300 ENVIRONMENT
      "POSEGEO_CLI=$<TARGET_FILE:posegeo_cli>;MPIEXEC=${MPIEXEC_EXECUTABLE};OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;PYTHONDONTWRITEBYTECODE=1")
  endforeach()
endif()

# The reproduced numbers pinned to the README's tables (issue 11): `reproduce --quick`
# always; the full run (about a minute) under the label `ci`, which scripts/test runs.
if(EXISTS /usr/bin/python3)
  foreach(which quick full)
    add_test(NAME reproduce_pinned_${which}
             COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/experiments/pinned_numbers_test.py ${which})
    set_tests_properties(reproduce_pinned_${which} PROPERTIES TIMEOUT 600 ENVIRONMENT
      "POSEGEO_CLI=$<TARGET_FILE:posegeo_cli>;PYTHONDONTWRITEBYTECODE=1")
  endforeach()
  set_tests_properties(reproduce_pinned_full PROPERTIES LABELS ci)
endif()

# The installed tree: examples/cpp built against it (CMake package and pkg-config) and
# the installed Python module (cmake/install_test.cmake). Needs the whole build.
add_test(NAME install_consumer
         COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DSOURCE=${PROJECT_SOURCE_DIR}
                 -DCXX=${CMAKE_CXX_COMPILER} "-DGENERATOR=${CMAKE_GENERATOR}" -DPYTHON=/usr/bin/python3
                 -DWANT_PYTHON=${POSEGEO_PYTHON} -P ${PROJECT_SOURCE_DIR}/cmake/install_test.cmake)
# A journey too (ctest -L journeys): install -> examples/cpp -> the CLI's numbers.
set_tests_properties(install_consumer PROPERTIES TIMEOUT 900 LABELS journeys)

add_subdirectory(viewer)
add_subdirectory(journeys)
