# ctest `install_consumer`: installs the build into BUILD/install-test, then configures,
# builds and runs examples/cpp against it with find_package(posegeo CONFIG), builds the
# same program with pkg-config's flags, and imports the installed Python module.
# cmake -DBUILD=<build dir> -DSOURCE=<source dir> -DCXX=<compiler> -DGENERATOR=<gen>
#       -DPYTHON=<interpreter or empty> -DPYDIR=<python dir relative to the prefix> -P install_test.cmake
set(prefix ${BUILD}/install-test)
set(work ${BUILD}/install-test-consumer)
file(REMOVE_RECURSE ${prefix} ${work})

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err
                  WORKING_DIRECTORY ${SOURCE})
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(out "${out}" PARENT_SCOPE)
endfunction()

run(${CMAKE_COMMAND} --install ${BUILD} --prefix ${prefix})
foreach(f bin/posegeo include/posegeo/core/skeleton.hpp include/posegeo/skeleton.hpp include/posegeo/dataset/rows_tsv.hpp)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "not installed: ${f}")
  endif()
endforeach()
# Not part of the package: the experiments and the internal seams.
file(GLOB_RECURSE private_installed ${prefix}/include/posegeo/experiments/* ${prefix}/lib*/libposegeo_experiments.a
     ${prefix}/include/posegeo/*/kinematic_plan.hpp ${prefix}/include/posegeo/*/pairwise_blocks.hpp)
if(private_installed)
  message(FATAL_ERROR "installed but private: ${private_installed}")
endif()
# Public headers are self-contained and need no JSON library.
file(GLOB_RECURSE headers ${prefix}/include/posegeo/*.hpp)
foreach(h ${headers})
  file(STRINGS ${h} bad REGEX "#include [<\"](nlohmann|ceres|CLI)/")
  if(bad)
    message(FATAL_ERROR "${h} includes a private dependency: ${bad}")
  endif()
endforeach()

# 1. CMake package.
run(${CMAKE_COMMAND} -S ${SOURCE}/examples/cpp -B ${work}/cmake -G ${GENERATOR}
    -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${prefix})
run(${CMAKE_COMMAND} --build ${work}/cmake)
run(${work}/cmake/posegeo_example)
set(cmake_out "${out}")
foreach(want "joints 31, dofs 56" "F root" "distance geodesic-approx frame 0 to 120")
  string(FIND "${cmake_out}" "${want}" at)
  if(at LESS 0)
    message(FATAL_ERROR "posegeo_example printed no '${want}':\n${cmake_out}")
  endif()
endforeach()

# The example's distances are the installed CLI's on the same pair (16_35 frame 0 and 120).
file(GLOB data_dirs ${SOURCE}/data/cmu ${SOURCE}/../shared/data/cmu)
if(DEFINED ENV{POSEGEO_DATA})
  list(PREPEND data_dirs $ENV{POSEGEO_DATA})
endif()
list(GET data_dirs 0 data)
set(d16 ${data}/subjects/16)
run(${prefix}/bin/posegeo distance --asf ${d16}/16.asf ${d16}/16_35.amc.gz@0 ${d16}/16_35.amc.gz@120 --json)
set(cli_json "${out}")
foreach(metric angle position spheres geodesic-approx geodesic)
  string(JSON cli GET "${cli_json}" distances ${metric})
  string(REGEX MATCH "distance ${metric} frame 0 to 120: ([^\n]+)" line "${cmake_out}")
  if(NOT line)
    message(FATAL_ERROR "posegeo_example printed no ${metric} distance:\n${cmake_out}")
  endif()
  set(example "${CMAKE_MATCH_1}")
  # The example prints %.9g: equal to the CLI's to 9 significant digits.
  execute_process(COMMAND ${PYTHON} -c "import sys; a, b = float(sys.argv[1]), float(sys.argv[2]); sys.exit(abs(a - b) > 1e-8 * max(1.0, abs(b)))"
                  ${example} ${cli} RESULT_VARIABLE differ)
  if(NOT differ EQUAL 0)
    message(FATAL_ERROR "posegeo_example's ${metric} distance ${example} is not the CLI's ${cli}")
  endif()
endforeach()

# 2. pkg-config, the same program.
find_program(PKG_CONFIG pkg-config)
if(PKG_CONFIG)
  file(GLOB pcdir ${prefix}/lib*/pkgconfig ${prefix}/lib/*/pkgconfig)
  set(ENV{PKG_CONFIG_PATH} "${pcdir}")
  run(${PKG_CONFIG} --cflags --libs posegeo)
  string(STRIP "${out}" flags)
  separate_arguments(flags UNIX_COMMAND "${flags}")
  file(MAKE_DIRECTORY ${work}/pc)
  run(${CXX} -std=c++20 -O2 ${SOURCE}/examples/cpp/main.cpp -o ${work}/pc/posegeo_example ${flags})
  run(${work}/pc/posegeo_example)
  if(NOT out STREQUAL cmake_out)
    message(FATAL_ERROR "the pkg-config build prints other numbers:\n${out}")
  endif()
endif()

# 3. Python: the package where the prefix's layout puts it (python/CMakeLists.txt).
if(WANT_PYTHON)
  file(GLOB pkg LIST_DIRECTORIES true ${prefix}/lib/python*/*-packages/posegeo)
  if(NOT pkg)
    message(FATAL_ERROR "no Python package installed under ${prefix}/lib/python*/")
  endif()
  list(GET pkg 0 pkg)
  get_filename_component(pypath ${pkg} DIRECTORY)
  set(ENV{PYTHONPATH} ${pypath})
  run(${PYTHON} -c "import posegeo, sys; assert posegeo.__file__.startswith(sys.argv[1]), posegeo.__file__; print(posegeo.metrics)" ${pypath})
endif()
message(STATUS "installed tree in ${prefix} works: CMake package, pkg-config, Python")
