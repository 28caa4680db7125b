# quatasc-bench: the main program (run, replay, and compare / merge / tune over quatasc::study).
add_executable(quatasc-bench ${CMAKE_CURRENT_LIST_DIR}/quatasc_bench.cpp ${CMAKE_CURRENT_LIST_DIR}/bench_tune_command.cpp
               ${CMAKE_CURRENT_LIST_DIR}/bench_compare_command.cpp ${CMAKE_CURRENT_LIST_DIR}/bench_slurm.cpp
               ${CMAKE_CURRENT_LIST_DIR}/bench_repeat_command.cpp)
target_link_libraries(quatasc-bench PRIVATE quatasc_study Boost::program_options quatasc_warnings)
# --extension PATH: the extension's calls of register_backend() & co. bind to this program's
# registries, which it exports (-rdynamic; docs/extending.md#extensions).
set_target_properties(quatasc-bench PROPERTIES ENABLE_EXPORTS ON)
if(TARGET quatasc_hardware)  # run --hardware egm (robot_link_tools.cmake)
  target_link_libraries(quatasc-bench PRIVATE quatasc_robot_link)
  target_compile_definitions(quatasc-bench PRIVATE QUATASC_WITH_HARDWARE=1)
endif()
install(TARGETS quatasc-bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
