# `cmake --install build --prefix P`: the executable, the public headers, the static
# libraries, a CMake package (find_package(posegeo CONFIG) -> posegeo::posegeo) and a
# pkg-config file (posegeo.pc). The Python module is installed by python/CMakeLists.txt.
include(CMakePackageConfigHelpers)

set(POSEGEO_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/posegeo CACHE STRING
    "Where the CMake package files go, relative to the prefix")
# posegeo_experiments (the paper's reproduction) and posegeo_internal are not installed.
set(_posegeo_install_libs posegeo_core posegeo_io posegeo_kinematics posegeo_dataset posegeo_measures posegeo_search
    posegeo_learn posegeo_view)

# Eigen's alignment of heap blocks (EIGEN_MAX_ALIGN_BYTES) follows the instruction set,
# and code that shares Eigen objects must agree on it: a consumer of a -march=native
# build compiles for the same instruction set.
if(POSEGEO_NATIVE)
  target_compile_options(posegeo_core INTERFACE $<INSTALL_INTERFACE:-march=native>)
endif()

install(TARGETS ${_posegeo_install_libs} posegeo EXPORT posegeoTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT devel
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS posegeo_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
# The experiments' header (include/posegeo/experiments) is not installed: nor is their library.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/posegeo DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        COMPONENT devel FILES_MATCHING PATTERN "*.hpp" PATTERN "experiments" EXCLUDE)
install(EXPORT posegeoTargets NAMESPACE posegeo:: DESTINATION ${POSEGEO_INSTALL_CMAKEDIR} COMPONENT devel)

set(POSEGEO_HAVE_SPECTRA ${spectra_FOUND})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/posegeoConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/posegeoConfig.cmake
                              INSTALL_DESTINATION ${POSEGEO_INSTALL_CMAKEDIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/posegeoConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/posegeoConfig.cmake ${PROJECT_BINARY_DIR}/posegeoConfigVersion.cmake
        DESTINATION ${POSEGEO_INSTALL_CMAKEDIR} COMPONENT devel)

# pkg-config: the libraries in link order, then what they need (Ceres is a shared
# library on Debian and brings its own dependencies).
set(POSEGEO_PC_LIBS "")
foreach(lib IN ITEMS posegeo_view posegeo_learn posegeo_search posegeo_measures posegeo_dataset posegeo_kinematics posegeo_io posegeo_core)
  if(TARGET ${lib})
    string(APPEND POSEGEO_PC_LIBS " -l${lib}")
  endif()
endforeach()
set(POSEGEO_PC_CFLAGS "-DEIGEN_DONT_PARALLELIZE")
if(POSEGEO_NATIVE)
  string(APPEND POSEGEO_PC_CFLAGS " -march=native")
endif()
if(spectra_FOUND)
  string(APPEND POSEGEO_PC_CFLAGS " -DPOSEGEO_HAVE_SPECTRA=1")
endif()
# Relocatable: the prefix is found from the .pc file's own place (`cmake --install
# --prefix P` may choose another prefix than the configured one).
file(RELATIVE_PATH POSEGEO_PC_TO_PREFIX /prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig /prefix)
configure_file(${CMAKE_CURRENT_LIST_DIR}/posegeo.pc.in ${PROJECT_BINARY_DIR}/posegeo.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/posegeo.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig COMPONENT devel)
