# quatasc::hardware tests (label "hardware"): wire formats, the UDP clients over loopback,
# their fault/security counters, a fuzz driver and the allocation checks.
if(TARGET quatasc_hardware)
  quatasc_add_gtest(quatasc_hardware_egm_codec_test SOURCES egm_codec_test.cpp LIBS quatasc_hardware LABELS hardware)
  quatasc_add_gtest(quatasc_hardware_rdt_test SOURCES rdt_test.cpp LIBS quatasc_hardware LABELS hardware)
  quatasc_add_gtest(quatasc_hardware_egm_client_test SOURCES egm_client_test.cpp LIBS quatasc_hardware LABELS hardware)
  quatasc_add_gtest(quatasc_hardware_egm_controller_fields_test SOURCES egm_controller_fields_test.cpp LIBS quatasc_hardware LABELS hardware)
  quatasc_add_gtest(quatasc_hardware_netft_client_test SOURCES netft_client_test.cpp LIBS quatasc_hardware LABELS hardware)
  quatasc_add_gtest(quatasc_hardware_netft_calibration_test SOURCES netft_calibration_test.cpp LIBS quatasc_hardware LABELS hardware)
  quatasc_add_gtest(quatasc_hardware_fuzz_test SOURCES fuzz_test.cpp LIBS quatasc_hardware LABELS hardware)
  quatasc_add_gtest(quatasc_hardware_link_watchdog_test SOURCES link_watchdog_test.cpp LIBS quatasc_hardware Threads::Threads LABELS hardware)
endif()

# The assembly over loopback UDP (robot_link: quatasc-sim-robot's server + the EGM plant),
# wall-clock paced: ~40 s in all, RUN_SERIAL so that it does not fight other tests for the cores.
if(TARGET quatasc_robot_link)
  quatasc_add_gtest(quatasc_hardware_egm_plant_test SOURCES egm_plant_test.cpp LIBS quatasc_robot_link LABELS hardware)
  quatasc_add_gtest(quatasc_hardware_loopback_sensor_test SOURCES loopback_sensor_test.cpp LIBS quatasc_robot_link Threads::Threads LABELS hardware)
  add_executable(quatasc_hardware_loopback_assembly_test loopback_assembly_test.cpp)
  target_link_libraries(quatasc_hardware_loopback_assembly_test PRIVATE quatasc_test_support quatasc_robot_link
                        Threads::Threads GTest::gtest_main quatasc_warnings)
  gtest_discover_tests(quatasc_hardware_loopback_assembly_test DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS hardware RUN_SERIAL TRUE TIMEOUT 120)
endif()

# Bad options of quatasc-sim-robot and of `quatasc-bench run --hardware egm`: one line naming the option, exit 1.
if(TARGET quatasc-sim-robot AND TARGET quatasc-bench)
  add_test(NAME hardware.cli_rejects_bad_options
    COMMAND ${CMAKE_COMMAND} -DSIM_ROBOT=$<TARGET_FILE:quatasc-sim-robot> -DBENCH=$<TARGET_FILE:quatasc-bench>
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_bad_options -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_bad_options.cmake)
  set_tests_properties(hardware.cli_rejects_bad_options PROPERTIES LABELS hardware TIMEOUT 120)
endif()

# ABB's abb_libegm against the loopback robot (only with QUATASC_ABB_LIBEGM_DIR).
include(${CMAKE_CURRENT_SOURCE_DIR}/libegm_interop.cmake)
