# quatasc-qp-microbench: Google Benchmark of one QP solve per backend on e-stop-like
# problems (IRB140, 6 joints, 5 task rows, 12 bounds), cold and warm, median / p99 / max.
# The problem generator is shared with the active-set tests (tests/fixtures).
add_executable(quatasc-qp-microbench ${CMAKE_CURRENT_LIST_DIR}/qp_microbench.cpp)
target_link_libraries(quatasc-qp-microbench PRIVATE
  quatasc_solvers quatasc_test_fixtures benchmark::benchmark quatasc_warnings)
target_compile_definitions(quatasc-qp-microbench PRIVATE
  QUATASC_BUILD_TYPE="${CMAKE_BUILD_TYPE}")

# quatasc-qp-count: the same cases with no timer, for valgrind's instruction counts.
add_executable(quatasc-qp-count ${CMAKE_CURRENT_LIST_DIR}/qp_instruction_count.cpp)
target_link_libraries(quatasc-qp-count PRIVATE quatasc_solvers quatasc_test_fixtures Boost::program_options quatasc_warnings)
