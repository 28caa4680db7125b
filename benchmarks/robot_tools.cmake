# quatasc-fk: tool pose of a URDF robot at named configurations or at a given q (the
# interim main job of the README until quatasc-bench runs the assembly).
add_executable(quatasc-fk ${CMAKE_CURRENT_LIST_DIR}/quatasc_fk.cpp)
target_link_libraries(quatasc-fk PRIVATE quatasc_urdf Boost::program_options quatasc_warnings)
install(TARGETS quatasc-fk RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
