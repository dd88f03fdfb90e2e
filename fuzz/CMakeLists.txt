# libFuzzer targets for the readers (POSEGEO_FUZZ=ON). See fuzz/README.md.
#
#   cmake -S . -B build-fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DPOSEGEO_FUZZ=ON \
#         -DPOSEGEO_PYTHON=OFF -DPOSEGEO_BENCH=OFF -DPOSEGEO_TESTS=OFF -DPOSEGEO_NATIVE=OFF
#   cmake --build build-fuzz --target fuzz_asf fuzz_amc fuzz_bvh fuzz_pose_ref
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "POSEGEO_FUZZ=ON needs clang (libFuzzer): configure a fresh build directory with "
                      "-DCMAKE_CXX_COMPILER=clang++ (the compiler here is ${CMAKE_CXX_COMPILER_ID} "
                      "${CMAKE_CXX_COMPILER_VERSION})")
endif()

# Every posegeo library gets coverage instrumentation and the sanitizers, so a
# bug inside the readers is caught where it happens. posegeo_flags is an
# interface target: properties added here are seen when the project is generated,
# after all libraries (defined above add_subdirectory(fuzz)) have linked it.
# -UNDEBUG keeps Eigen's bounds assertions and the library's asserts on.
target_compile_options(posegeo_flags INTERFACE
  -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
  -fno-omit-frame-pointer -g -UNDEBUG)
target_link_options(posegeo_flags INTERFACE -fsanitize=address,undefined)

# The skeleton fuzz_amc reads its motions onto (CMU subject 16), compiled in so
# the binary needs no files at run time.
set(POSEGEO_FUZZ_ASF ${CMAKE_CURRENT_SOURCE_DIR}/amc_skeleton.asf)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${POSEGEO_FUZZ_ASF})
file(READ ${POSEGEO_FUZZ_ASF} POSEGEO_FUZZ_ASF_TEXT)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/amc_skeleton.inc.tmp
     "// Generated from fuzz/amc_skeleton.asf by fuzz/CMakeLists.txt.\n"
     "R\"posegeo_asf(${POSEGEO_FUZZ_ASF_TEXT})posegeo_asf\"\n")
configure_file(${CMAKE_CURRENT_BINARY_DIR}/amc_skeleton.inc.tmp ${CMAKE_CURRENT_BINARY_DIR}/amc_skeleton.inc COPYONLY)

set(POSEGEO_FUZZ_TARGETS asf amc bvh pose_ref)
foreach(t IN LISTS POSEGEO_FUZZ_TARGETS)
  add_executable(fuzz_${t} fuzz_${t}.cpp)
  target_include_directories(fuzz_${t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
  target_link_libraries(fuzz_${t} PRIVATE posegeo_io posegeo_flags)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
# fuzz_asf also runs forward kinematics on every skeleton it accepts.
target_link_libraries(fuzz_asf PRIVATE posegeo_kinematics)

# Replays: every finding (fuzz/regressions/<target>/*) and every seed
# (fuzz/corpus/<target>/*) runs once through its target; any crash, sanitizer
# report, unexpected exception or input over 2 s fails the test. The globs are
# redone at build time, so a new file needs no re-configure.
enable_testing()
foreach(t IN LISTS POSEGEO_FUZZ_TARGETS)
  foreach(kind regressions corpus)
    file(GLOB inputs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${kind}/${t}/*)
    list(FILTER inputs EXCLUDE REGEX "/README[^/]*$")
    if(inputs)
      add_test(NAME fuzz_${t}_${kind} COMMAND fuzz_${t} -rss_limit_mb=2048 -timeout=2 ${inputs})
      set_tests_properties(fuzz_${t}_${kind} PROPERTIES TIMEOUT 300 LABELS fuzz
                           ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1:abort_on_error=1;UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
    endif()
  endforeach()
endforeach()
