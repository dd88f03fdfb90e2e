# The Python module `posegeo` (pybind11). Builds ${CMAKE_BINARY_DIR}/python/posegeo/,
# a complete package (pure-Python files, stubs and _posegeo*.so), so that
#   PYTHONPATH=build/python /usr/bin/python3 -c "import posegeo"
# works right after the top-level build.

# Debian's interpreter is the one with numpy; the first `python3` on PATH may
# not be. A user (or scikit-build-core) setting Python_EXECUTABLE wins.
if(NOT DEFINED Python_EXECUTABLE AND NOT DEFINED PYTHON_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter for the posegeo module")
endif()
if(DEFINED Python_EXECUTABLE AND NOT DEFINED PYTHON_EXECUTABLE)
  set(PYTHON_EXECUTABLE ${Python_EXECUTABLE} CACHE FILEPATH "Python interpreter (pybind11's classic mode)")
endif()

# FindPython first: pybind11 then uses it (its "new" mode) instead of FindPythonLibsNew.
find_package(Python 3.8 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT pybind11_FOUND)
  # pip's pybind11 (e.g. in an isolated `pip install .` build) knows where its CMake files are.
  execute_process(COMMAND ${Python_EXECUTABLE} -m pybind11 --cmakedir
                  OUTPUT_VARIABLE _posegeo_pybind11_dir OUTPUT_STRIP_TRAILING_WHITESPACE
                  RESULT_VARIABLE _posegeo_pybind11_rc ERROR_QUIET)
  if(_posegeo_pybind11_rc EQUAL 0)
    set(pybind11_DIR ${_posegeo_pybind11_dir})
  endif()
  find_package(pybind11 2.6 CONFIG REQUIRED)
endif()

set(POSEGEO_PY_OUT ${CMAKE_BINARY_DIR}/python/posegeo)

file(GLOB POSEGEO_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# No LTO: the bindings are a thin shell over static libraries built without it,
# and pybind11's default -flto only made a slow serial link (defining the
# variable, even OFF, tells pybind11 to leave LTO to CMake).
set(CMAKE_INTERPROCEDURAL_OPTIMIZATION OFF)
pybind11_add_module(_posegeo MODULE ${POSEGEO_PY_SOURCES})
target_include_directories(_posegeo PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(_posegeo PRIVATE posegeo_internal posegeo_flags)
target_compile_definitions(_posegeo PRIVATE POSEGEO_VERSION="${PROJECT_VERSION}")
posegeo_pch(_posegeo <pybind11/pybind11.h> <pybind11/numpy.h> <pybind11/stl.h> <Eigen/Core>)
set_target_properties(_posegeo PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${POSEGEO_PY_OUT}
  LIBRARY_OUTPUT_DIRECTORY_DEBUG ${POSEGEO_PY_OUT}
  LIBRARY_OUTPUT_DIRECTORY_RELEASE ${POSEGEO_PY_OUT}
  LIBRARY_OUTPUT_DIRECTORY_RELWITHDEBINFO ${POSEGEO_PY_OUT}
  LIBRARY_OUTPUT_DIRECTORY_MINSIZEREL ${POSEGEO_PY_OUT})

# The pure-Python part of the package, copied beside the module at build time
# (so edits show up after `cmake --build`, not only after a re-configure).
file(GLOB POSEGEO_PY_FILES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/posegeo/*.py ${CMAKE_CURRENT_SOURCE_DIR}/posegeo/*.pyi
     ${CMAKE_CURRENT_SOURCE_DIR}/posegeo/py.typed)
set(_posegeo_py_copies)
foreach(src ${POSEGEO_PY_FILES})
  get_filename_component(name ${src} NAME)
  add_custom_command(OUTPUT ${POSEGEO_PY_OUT}/${name}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${src} ${POSEGEO_PY_OUT}/${name}
                     DEPENDS ${src} VERBATIM)
  list(APPEND _posegeo_py_copies ${POSEGEO_PY_OUT}/${name})
endforeach()
add_custom_target(posegeo_python_files ALL DEPENDS ${_posegeo_py_copies})
add_dependencies(_posegeo posegeo_python_files)

# Installation. `pip install .` (scikit-build-core, SKBUILD set) takes the
# Python files from python/posegeo (pyproject's wheel.packages) and the module
# from here. A plain `cmake --install --prefix P` puts the package in P/<dir>, <dir>
# relative to the prefix: Debian's layout (lib/python3/dist-packages, which
# /usr/bin/python3 reads for the prefix /usr) where this is Debian, else
# lib/pythonX.Y/site-packages. Set -DPOSEGEO_INSTALL_PYTHONDIR (relative or
# absolute) to choose, or to "" for no Python package.
if(EXISTS /usr/lib/python3/dist-packages)
  set(_posegeo_py_default lib/python3/dist-packages)
else()
  set(_posegeo_py_default lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages)
endif()
set(POSEGEO_INSTALL_PYTHONDIR ${_posegeo_py_default} CACHE STRING
    "Where `cmake --install` puts the posegeo package, relative to the prefix (empty: nowhere)")
if(SKBUILD)
  install(TARGETS _posegeo LIBRARY DESTINATION posegeo COMPONENT python)
elseif(POSEGEO_INSTALL_PYTHONDIR)
  install(TARGETS _posegeo LIBRARY DESTINATION ${POSEGEO_INSTALL_PYTHONDIR}/posegeo COMPONENT python)
  install(FILES ${POSEGEO_PY_FILES} DESTINATION ${POSEGEO_INSTALL_PYTHONDIR}/posegeo COMPONENT python)
endif()

if(POSEGEO_TESTS)
  add_test(NAME python_tests
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(python_tests PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;POSEGEO_CLI=$<TARGET_FILE:posegeo_cli>;MPLBACKEND=Agg;PYTHONDONTWRITEBYTECODE=1"
    TIMEOUT 600)
endif()
