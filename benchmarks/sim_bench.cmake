# quatasc-sim-bench: physics sub-steps per second and real-time factor of the Bullet
# e-stop scene in its contact situations (free, face, rim, in_hole, inserted) and the whole default
# assembly, for each hole model, with the build type.
add_executable(quatasc-sim-bench ${CMAKE_CURRENT_LIST_DIR}/sim_bench.cpp)
target_link_libraries(quatasc-sim-bench PRIVATE quatasc_sim quatasc_assembly Boost::program_options quatasc_warnings)
target_compile_definitions(quatasc-sim-bench PRIVATE
  QUATASC_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
install(TARGETS quatasc-sim-bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
