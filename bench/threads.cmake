# The cost of a parallel section: a fresh thread per section against the library's
# worker pool (Google Benchmark). See bench/README.md, "Worker threads".
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(pcl_loops_bench_threads ${CMAKE_CURRENT_LIST_DIR}/bench_threads.cpp)
  target_link_libraries(pcl_loops_bench_threads PRIVATE pcl_loops benchmark::benchmark)
endif()
