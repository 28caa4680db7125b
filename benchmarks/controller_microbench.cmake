# quatasc-controller-microbench: one controller step per solver, loop closure, one physics sub-step.
add_executable(quatasc-controller-microbench ${CMAKE_CURRENT_LIST_DIR}/controller_microbench.cpp)
target_link_libraries(quatasc-controller-microbench PRIVATE quatasc_assembly benchmark::benchmark quatasc_warnings)
target_compile_definitions(quatasc-controller-microbench PRIVATE QUATASC_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
