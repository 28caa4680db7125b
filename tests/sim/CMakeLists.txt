# quatasc::sim tests (label "sim"). The contact tests simulate a few seconds in total;
# run them in a Release build.
quatasc_add_gtest(quatasc_sim_config_test SOURCES scene_config_test.cpp LIBS quatasc_sim LABELS sim)
quatasc_add_gtest(quatasc_sim_servo_test SOURCES servo_test.cpp LIBS quatasc_sim LABELS sim)
quatasc_add_gtest(quatasc_sim_sensor_test SOURCES ft_sensor_test.cpp LIBS quatasc_sim LABELS sim)
quatasc_add_gtest(quatasc_sim_contact_test SOURCES contact_test.cpp LIBS quatasc_sim LABELS sim)
quatasc_add_gtest(quatasc_sim_determinism_test SOURCES determinism_test.cpp LIBS quatasc_sim Threads::Threads LABELS sim)
quatasc_add_gtest(quatasc_sim_robot_test SOURCES robot_scene_test.cpp LIBS quatasc_sim quatasc_urdf LABELS sim)
quatasc_add_gtest(quatasc_sim_allocation_test SOURCES allocation_test.cpp LIBS quatasc_sim LABELS sim)
quatasc_add_gtest(quatasc_sim_hole_agreement_test SOURCES hole_agreement_test.cpp LIBS quatasc_sim LABELS sim)
# The analytic hole model's geometry (an internal header of src/sim, and Bullet's).
pkg_check_modules(QUATASC_TEST_BULLET REQUIRED IMPORTED_TARGET bullet-float64)
quatasc_add_gtest(quatasc_sim_hole_contact_test SOURCES hole_contact_test.cpp LIBS quatasc_sim PkgConfig::QUATASC_TEST_BULLET LABELS sim)
target_include_directories(quatasc_sim_hole_contact_test PRIVATE ${PROJECT_SOURCE_DIR}/src)
quatasc_add_gtest(quatasc_sim_separated_pairs_test SOURCES separated_pairs_test.cpp LIBS quatasc_sim PkgConfig::QUATASC_TEST_BULLET LABELS sim)
target_include_directories(quatasc_sim_separated_pairs_test PRIVATE ${PROJECT_SOURCE_DIR}/src)
quatasc_add_gtest(quatasc_sim_inlined_pass_solver_test SOURCES inlined_pass_solver_test.cpp LIBS quatasc_sim PkgConfig::QUATASC_TEST_BULLET LABELS sim)
target_include_directories(quatasc_sim_inlined_pass_solver_test PRIVATE ${PROJECT_SOURCE_DIR}/src)
