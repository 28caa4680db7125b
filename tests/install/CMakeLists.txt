# Install the built project into a scratch prefix, then configure, build and run the
# consumer project in consumer/ against it with find_package(quatasc). Needs the whole
# project built (cmake --install installs every target).
set(QUATASC_INSTALL_TEST_DIR ${CMAKE_CURRENT_BINARY_DIR}/install_test)
add_test(NAME install.consumer
  COMMAND ${CMAKE_COMMAND}
    -DQUATASC_BUILD_DIR=${PROJECT_BINARY_DIR}
    -DPREFIX=${QUATASC_INSTALL_TEST_DIR}/prefix
    -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DCONSUMER_BUILD_DIR=${QUATASC_INSTALL_TEST_DIR}/consumer-build
    "-DGENERATOR=${CMAKE_GENERATOR}"
    -DDATA_DIR=${CMAKE_INSTALL_DATADIR}
    -DLIB_DIR=${CMAKE_INSTALL_LIBDIR}
    -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
    "-DPYTHON=$<$<TARGET_EXISTS:quatasc_python>:${Python3_EXECUTABLE}>"
    "-DPYTHON_INSTALL_DIR=${QUATASC_PYTHON_INSTALL_DIR}"
    "-DVIEWER_TEMPLATE=$<$<BOOL:${QUATASC_WITH_VIEWER}>:${QUATASC_VIEWER_BUILD_DIR}/replay_template.html>"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
# The consumer itself checks the pose it prints and exits non-zero on a mismatch; with the
# Python module built, the installed package is imported from the prefix and used.
set_tests_properties(install.consumer PROPERTIES LABELS "install" TIMEOUT 600)
