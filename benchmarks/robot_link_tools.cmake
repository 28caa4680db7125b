# The loopback robot quatasc-sim-robot (issue 17): the Bullet scene served as an EGM controller
# and a Net F/T sensor, on quatasc_robot_link (src/robot_link/).
if(TARGET quatasc_robot_link)
  add_executable(quatasc-sim-robot ${CMAKE_CURRENT_LIST_DIR}/quatasc_sim_robot.cpp)
  target_link_libraries(quatasc-sim-robot PRIVATE quatasc_robot_link Boost::program_options quatasc_warnings)
  install(TARGETS quatasc-sim-robot RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
