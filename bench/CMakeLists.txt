add_executable(pcl_loops_bench bench_loops.cpp)
# CGAL only for the --cgal-only baseline (the library keeps CGAL private).
target_link_libraries(pcl_loops_bench PRIVATE pcl_loops pcl_search pcl_kdtree CGAL::CGAL)
target_compile_definitions(pcl_loops_bench PRIVATE CGAL_DISABLE_ROUNDING_MATH_CHECK)

# Further benchmarks, each registered by its own bench/*.cmake file.
file(GLOB BENCH_CMAKE_PARTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(part ${BENCH_CMAKE_PARTS})
  include(${part})
endforeach()

# The bench's own option checks (not a timing: the bench is run by hand, bench/README.md).
if(PCL_LOOPS_BUILD_TESTS)
  add_test(NAME bench_loops_repeat
           COMMAND pcl_loops_bench --shape torus --points 2000 --factor 8 --loop-repeat 2)
  set_tests_properties(bench_loops_repeat PROPERTIES
                       PASS_REGULAR_EXPRESSION "\"loop_repeat\":2,\"loop_stage_min_ms\":[0-9.]+,.*\"rank\":2|\"rank\":2,.*\"loop_repeat\":2,\"loop_stage_min_ms\":[0-9.]+")
  add_test(NAME bench_loops_rejects_bad_work_limit
           COMMAND pcl_loops_bench --shape torus --points 2000 --factor 8 --work-limit -1)
  set_tests_properties(bench_loops_rejects_bad_work_limit PROPERTIES
                       PASS_REGULAR_EXPRESSION "--work-limit: a finite number of settled vertices per vertex, at least 0 \\(0: none\\), not '-1'")
  add_test(NAME bench_loops_rejects_bad_repeat
           COMMAND pcl_loops_bench --shape torus --points 2000 --factor 8 --loop-repeat 0)
  set_tests_properties(bench_loops_rejects_bad_repeat PROPERTIES
                       PASS_REGULAR_EXPRESSION "--loop-repeat: a count of at least 1 \\(at most 1000\\), not '0'")
  add_test(NAME bench_loops_rejects_repeat_without_loop_stage
           COMMAND pcl_loops_bench --shape torus --points 2000 --cgal-only --loop-repeat 2)
  set_tests_properties(bench_loops_rejects_repeat_without_loop_stage PROPERTIES
                       PASS_REGULAR_EXPRESSION "--loop-repeat repeats the loop stage \\(exact, plain or approximate\\); not with --cgal-only")
endif()
