# quatasc-bench: the main program (run / compare / merge / tune).
add_library(quatasc_bench_lib STATIC
  ${CMAKE_CURRENT_LIST_DIR}/bench/table.cpp
  ${CMAKE_CURRENT_LIST_DIR}/bench/compare.cpp
  ${CMAKE_CURRENT_LIST_DIR}/bench/report.cpp
  ${CMAKE_CURRENT_LIST_DIR}/bench/paired.cpp
  ${CMAKE_CURRENT_LIST_DIR}/bench/names.cpp)
target_include_directories(quatasc_bench_lib PUBLIC ${CMAKE_CURRENT_LIST_DIR})
target_compile_definitions(quatasc_bench_lib PRIVATE QUATASC_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
target_link_libraries(quatasc_bench_lib PUBLIC quatasc_assembly PRIVATE quatasc_warnings)

add_executable(quatasc-bench ${CMAKE_CURRENT_LIST_DIR}/quatasc_bench.cpp ${CMAKE_CURRENT_LIST_DIR}/bench_tune_command.cpp)
target_link_libraries(quatasc-bench PRIVATE quatasc_bench_lib quatasc_tune Boost::program_options quatasc_warnings)
if(TARGET quatasc_hardware)  # run --hardware egm (robot_link_tools.cmake)
  target_link_libraries(quatasc-bench PRIVATE quatasc_robot_link)
  target_compile_definitions(quatasc-bench PRIVATE QUATASC_WITH_HARDWARE=1)
endif()
install(TARGETS quatasc-bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
