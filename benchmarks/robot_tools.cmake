# quatasc-fk: tool pose of a URDF robot at named configurations or at a given q (the
# interim main job of the README until quatasc-bench runs the assembly).
add_executable(quatasc-fk ${CMAKE_CURRENT_LIST_DIR}/quatasc_fk.cpp)
target_link_libraries(quatasc-fk PRIVATE quatasc_urdf Boost::program_options quatasc_warnings)
# Default data: <prefix>/share/quatasc when installed (found from the executable's path),
# else the source tree's data/ (this definition).
target_compile_definitions(quatasc-fk PRIVATE
  QUATASC_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
  QUATASC_INSTALL_DATA_SUBDIR="${CMAKE_INSTALL_DATADIR}/quatasc")
install(TARGETS quatasc-fk RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
