# quatasc::hardware tests (label "hardware"): wire formats, the UDP clients over loopback,
# their fault/security counters, a fuzz driver and the allocation checks.
if(TARGET quatasc_hardware)
  quatasc_add_gtest(quatasc_hardware_egm_codec_test SOURCES egm_codec_test.cpp LIBS quatasc_hardware LABELS hardware)
  quatasc_add_gtest(quatasc_hardware_rdt_test SOURCES rdt_test.cpp LIBS quatasc_hardware LABELS hardware)
  quatasc_add_gtest(quatasc_hardware_egm_client_test SOURCES egm_client_test.cpp LIBS quatasc_hardware LABELS hardware)
  quatasc_add_gtest(quatasc_hardware_netft_client_test SOURCES netft_client_test.cpp LIBS quatasc_hardware LABELS hardware)
  quatasc_add_gtest(quatasc_hardware_fuzz_test SOURCES fuzz_test.cpp LIBS quatasc_hardware LABELS hardware)
  quatasc_add_gtest(quatasc_hardware_link_watchdog_test SOURCES link_watchdog_test.cpp LIBS quatasc_hardware Threads::Threads LABELS hardware)
endif()
