cmake_minimum_required(VERSION 3.20)
project(posegeo VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)  # the Python module links the static libraries
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

option(POSEGEO_NATIVE "Build for the host's instruction set (-march=native)" ON)
option(POSEGEO_TESTS "Build the tests" ON)
option(POSEGEO_BENCH "Build the benchmarks" ON)
option(POSEGEO_PYTHON "Build the Python module" ON)
option(POSEGEO_FUZZ "Build the libFuzzer targets (clang)" OFF)
option(POSEGEO_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# CLI11 2.1 (Debian's) is header-only and costs ~5 s of parsing per translation unit,
# gtest, nlohmann-json and Eigen a few more: precompiled once per target, they take
# minutes off a build from scratch (CI builds twice). OFF checks that every file
# includes what it uses.
option(POSEGEO_PCH "Precompile the heavy third-party headers per target" ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(ZLIB REQUIRED)
find_package(Ceres REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(spectra QUIET)
include(GNUInstallDirs)

# Flags shared by every posegeo target (not by the dependencies).
add_library(posegeo_flags INTERFACE)
# GCC 12 + -march=native floods false -Wmaybe-uninitialized from Eigen's AVX-512 code.
target_compile_options(posegeo_flags INTERFACE -Wall -Wextra -Wno-unused-parameter
                       $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
if(POSEGEO_NATIVE)
  target_compile_options(posegeo_flags INTERFACE -march=native)
endif()
if(POSEGEO_SANITIZE)
  target_compile_options(posegeo_flags INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                         -fno-sanitize-recover=undefined)
  target_link_options(posegeo_flags INTERFACE -fsanitize=address,undefined)
endif()

# posegeo_pch(target header...): the target's translation units see these headers
# precompiled. Only third-party headers: posegeo's own change too often.
function(posegeo_pch target)
  if(POSEGEO_PCH)
    target_precompile_headers(${target} PRIVATE ${ARGN})
  endif()
endfunction()

# The library is split into layers; each layer links only the ones below it
# (core -> io, kinematics -> dataset -> measures -> search/learn/view ->
# experiments; docs/architecture.md), so the linker checks that nothing upstream
# uses what is downstream. Each layer's private headers are included from the
# internal root src/ ("core/kinematic_plan.hpp"), never by ../ paths.
function(posegeo_layer name)
  cmake_parse_arguments(L "" "" "SOURCES;DEPS" ${ARGN})
  if(NOT L_SOURCES)  # a layer still being written
    file(WRITE ${PROJECT_BINARY_DIR}/${name}_empty.cpp "// no sources yet\n")
    set(L_SOURCES ${PROJECT_BINARY_DIR}/${name}_empty.cpp)
  endif()
  add_library(${name} STATIC ${L_SOURCES})
  target_include_directories(${name} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                            $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
                                     PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(${name} PUBLIC ${L_DEPS} PRIVATE $<BUILD_INTERFACE:posegeo_flags>)
endfunction()

file(GLOB POSEGEO_CORE_SOURCES CONFIGURE_DEPENDS src/core/*.cpp)
posegeo_layer(posegeo_core SOURCES ${POSEGEO_CORE_SOURCES} DEPS Eigen3::Eigen)
# Eigen would split its matrix products by the OpenMP thread count, and so change
# their rounding with it; posegeo parallelises over pairs instead. PUBLIC, so every
# translation unit that sees Eigen agrees (one definition of each template).
target_compile_definitions(posegeo_core PUBLIC EIGEN_DONT_PARALLELIZE)

# Files: ASF, AMC, BVH, .npy, gzip, and the one output rule (temporary, then rename).
file(GLOB POSEGEO_IO_SOURCES CONFIGURE_DEPENDS src/io/*.cpp)
posegeo_layer(posegeo_io SOURCES ${POSEGEO_IO_SOURCES} DEPS posegeo_core ZLIB::ZLIB)

file(GLOB POSEGEO_KIN_SOURCES CONFIGURE_DEPENDS src/kinematics/*.cpp)
posegeo_layer(posegeo_kinematics SOURCES ${POSEGEO_KIN_SOURCES} DEPS posegeo_core)

# The data-set layer: motions onto one model (MotionLoader), frame selection,
# pose sets, the data folder and manifest, and every file that flows between
# commands (rows.tsv, knn's files).
file(GLOB POSEGEO_DATASET_SOURCES CONFIGURE_DEPENDS src/dataset/*.cpp)
posegeo_layer(posegeo_dataset SOURCES ${POSEGEO_DATASET_SOURCES} DEPS posegeo_io posegeo_kinematics)

file(GLOB POSEGEO_MEASURES_SOURCES CONFIGURE_DEPENDS src/measures/*.cpp)
posegeo_layer(posegeo_measures SOURCES ${POSEGEO_MEASURES_SOURCES}
              DEPS posegeo_dataset Ceres::ceres OpenMP::OpenMP_CXX)

# Exact k-NN search (src/search): lower-bound features, a float GEMM on their principal axes.
file(GLOB POSEGEO_SEARCH_SOURCES CONFIGURE_DEPENDS src/search/*.cpp)
posegeo_layer(posegeo_search SOURCES ${POSEGEO_SEARCH_SOURCES} DEPS posegeo_measures)

file(GLOB POSEGEO_LEARN_SOURCES CONFIGURE_DEPENDS src/learn/*.cpp src/stats/*.cpp)
posegeo_layer(posegeo_learn SOURCES ${POSEGEO_LEARN_SOURCES} DEPS Eigen3::Eigen)
if(spectra_FOUND)
  target_link_libraries(posegeo_learn PUBLIC Spectra::Spectra)
  target_compile_definitions(posegeo_learn PUBLIC POSEGEO_HAVE_SPECTRA=1)
endif()

include(viewer/viewer.cmake)  # posegeo_view: the browser viewer's page and scene data

file(GLOB POSEGEO_EXP_SOURCES CONFIGURE_DEPENDS experiments/*.cpp)
if(POSEGEO_EXP_SOURCES)
  posegeo_layer(posegeo_experiments SOURCES ${POSEGEO_EXP_SOURCES}
                DEPS posegeo_measures posegeo_learn posegeo_view $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
  target_compile_definitions(posegeo_experiments PRIVATE
    POSEGEO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  posegeo_pch(posegeo_experiments <nlohmann/json.hpp> <Eigen/Dense> <vector> <string>)
endif()

# Everything, for the CLI, the Python module and the tests.
add_library(posegeo INTERFACE)
target_link_libraries(posegeo INTERFACE posegeo_measures posegeo_search posegeo_learn posegeo_view)

# posegeo's own programs (the CLI, Python, tests, benchmarks, the MPI driver): the
# library, the experiments and the private headers under src/ (seams that are not
# public API: the evaluation plan, the MPI hooks, what is exposed for tests).
# Never installed.
add_library(posegeo_internal INTERFACE)
target_link_libraries(posegeo_internal INTERFACE posegeo)
target_include_directories(posegeo_internal INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>)
if(TARGET posegeo_experiments)
  target_link_libraries(posegeo_internal INTERFACE posegeo_experiments)
endif()

file(GLOB POSEGEO_APP_SOURCES CONFIGURE_DEPENDS apps/posegeo/*.cpp)
add_executable(posegeo_cli ${POSEGEO_APP_SOURCES})
set_target_properties(posegeo_cli PROPERTIES OUTPUT_NAME posegeo
                      RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(posegeo_cli PRIVATE posegeo_internal CLI11::CLI11 nlohmann_json::nlohmann_json posegeo_flags)
posegeo_pch(posegeo_cli <CLI/CLI.hpp> <nlohmann/json.hpp> <Eigen/Core> <iostream> <string> <vector>)

# `posegeo matrix` and `posegeo knn` under mpirun (src/mpi, apps/posegeo/cluster.hpp):
# on by default where an MPI is found (Debian: libopenmpi-dev, openmpi-bin). Only
# the CLI links it; the library and the plain run are the same either way.
if(NOT DEFINED POSEGEO_MPI)
  find_package(MPI QUIET COMPONENTS CXX)
endif()
option(POSEGEO_MPI "posegeo matrix/knn under mpirun (MPI-IO output)" ${MPI_CXX_FOUND})
if(POSEGEO_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
  file(GLOB POSEGEO_MPI_SOURCES CONFIGURE_DEPENDS src/mpi/*.cpp)
  posegeo_layer(posegeo_mpi SOURCES ${POSEGEO_MPI_SOURCES} DEPS posegeo_measures posegeo_search posegeo_dataset MPI::MPI_CXX)
  target_include_directories(posegeo_mpi PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src/mpi>)
  target_link_libraries(posegeo_cli PRIVATE posegeo_mpi)
  target_compile_definitions(posegeo_cli PRIVATE POSEGEO_MPI=1)
endif()
message(STATUS "posegeo: MPI ${POSEGEO_MPI}")

include(cmake/install.cmake)

if(POSEGEO_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(POSEGEO_BENCH)
  add_subdirectory(bench)
endif()
if(POSEGEO_PYTHON AND EXISTS ${PROJECT_SOURCE_DIR}/python/CMakeLists.txt)
  add_subdirectory(python)
endif()
if(POSEGEO_FUZZ)
  add_subdirectory(fuzz)
endif()
