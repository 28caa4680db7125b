# cmake -P script of the install.consumer test (see CMakeLists.txt for the variables).
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    string(REPLACE ";" " " cmd "${ARGN}")
    message(FATAL_ERROR "install.consumer: '${cmd}' failed (${rc})")
  endif()
endfunction()

# A fresh prefix and consumer build each run, so the test sees only what is installed.
file(REMOVE_RECURSE ${PREFIX} ${CONSUMER_BUILD_DIR})
run(${CMAKE_COMMAND} --install ${QUATASC_BUILD_DIR} --prefix ${PREFIX})
run(${CMAKE_COMMAND} -S ${CONSUMER_SOURCE_DIR} -B ${CONSUMER_BUILD_DIR} -G "${GENERATOR}"
    -DCMAKE_BUILD_TYPE=${BUILD_TYPE} -DCMAKE_PREFIX_PATH=${PREFIX} -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
run(${CMAKE_COMMAND} --build ${CONSUMER_BUILD_DIR})
run(${CONSUMER_BUILD_DIR}/consumer ${PREFIX}/${DATA_DIR}/quatasc/robots/irb140.urdf)
run(${CONSUMER_BUILD_DIR}/consumer_umbrella ${PREFIX}/${DATA_DIR}/quatasc/tasks/estop_insertion.yaml)
# The Python package as installed (a path relative to the prefix: the default one).
if(PYTHON AND NOT IS_ABSOLUTE "${PYTHON_INSTALL_DIR}")
  set(site ${PREFIX}/${PYTHON_INSTALL_DIR})
  run(${CMAKE_COMMAND} -E env PYTHONPATH=${site} ${PYTHON} ${CMAKE_CURRENT_LIST_DIR}/check_python_package.py ${site}
      ${PREFIX}/${DATA_DIR}/quatasc/robots/irb140.urdf)
endif()
