find_package(benchmark REQUIRED)
# One benchmark executable per file: bench/<name>_bench.cpp -> bench_<name>.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(src ${sources})
  get_filename_component(stem ${src} NAME_WE)
  string(REGEX REPLACE "_bench$" "" name ${stem})
  add_executable(bench_${name} ${src})
  target_link_libraries(bench_${name} PRIVATE posegeo benchmark::benchmark benchmark::benchmark_main posegeo_flags)
endforeach()
