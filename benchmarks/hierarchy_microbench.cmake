# quatasc-hierarchy-microbench: the hierarchical QP at the e-stop size (n = 6, 2 levels),
# whole cascade and per-level QP times against today's single-level QP.
add_executable(quatasc-hierarchy-microbench ${CMAKE_CURRENT_LIST_DIR}/hierarchy_microbench.cpp)
target_include_directories(quatasc-hierarchy-microbench PRIVATE ${CMAKE_CURRENT_LIST_DIR})
target_link_libraries(quatasc-hierarchy-microbench PRIVATE quatasc_solvers quatasc_test_fixtures quatasc_warnings)
target_compile_definitions(quatasc-hierarchy-microbench PRIVATE
  QUATASC_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
