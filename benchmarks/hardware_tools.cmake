# quatasc-egm-link-bench: the EGM link and client alone over loopback UDP (docs/real_robot.md).
if(TARGET quatasc_hardware)
  add_executable(quatasc-egm-link-bench ${CMAKE_CURRENT_LIST_DIR}/egm_link_bench.cpp)
  target_link_libraries(quatasc-egm-link-bench PRIVATE quatasc_hardware Boost::program_options Threads::Threads quatasc_warnings)
  install(TARGETS quatasc-egm-link-bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
