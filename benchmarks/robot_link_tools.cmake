# The assembly over the network (issue 17): the EGM + RDT plant of `quatasc-bench run
# --hardware egm` and the loopback robot quatasc-sim-robot. A library of its own, beside the
# programs, so that quatasc::assembly stays independent of quatasc::hardware.
if(TARGET quatasc_hardware)
  add_library(quatasc_robot_link STATIC
    ${CMAKE_CURRENT_LIST_DIR}/robot_link/egm_plant.cpp
    ${CMAKE_CURRENT_LIST_DIR}/robot_link/sim_robot.cpp)
  target_include_directories(quatasc_robot_link PUBLIC ${CMAKE_CURRENT_LIST_DIR})
  target_link_libraries(quatasc_robot_link PUBLIC quatasc_assembly quatasc_hardware PRIVATE quatasc_warnings)

  add_executable(quatasc-sim-robot ${CMAKE_CURRENT_LIST_DIR}/quatasc_sim_robot.cpp)
  target_link_libraries(quatasc-sim-robot PRIVATE quatasc_robot_link Boost::program_options quatasc_warnings)
  install(TARGETS quatasc-sim-robot RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
