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
# quatasc::core alone: finding any other package would fail (they are disabled), and the
# consumer project checks that no other component's target appears.
set(build ${CONSUMER_BUILD_DIR}/core)
run(${CMAKE_COMMAND} -S ${CONSUMER_SOURCE_DIR} -B ${build} -G "${GENERATOR}" -DCONSUMER_SET=core
    -DCMAKE_BUILD_TYPE=${BUILD_TYPE} -DCMAKE_PREFIX_PATH=${PREFIX} -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF
    -DCMAKE_DISABLE_FIND_PACKAGE_PkgConfig=ON -DCMAKE_DISABLE_FIND_PACKAGE_yaml-cpp=ON
    -DCMAKE_DISABLE_FIND_PACKAGE_Protobuf=ON)
run(${CMAKE_COMMAND} --build ${build})
run(${build}/consumer_core)
# core + urdf: urdfdom through pkg-config, nothing else.
set(build ${CONSUMER_BUILD_DIR}/urdf)
run(${CMAKE_COMMAND} -S ${CONSUMER_SOURCE_DIR} -B ${build} -G "${GENERATOR}" -DCONSUMER_SET=urdf
    -DCMAKE_BUILD_TYPE=${BUILD_TYPE} -DCMAKE_PREFIX_PATH=${PREFIX} -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF
    -DCMAKE_DISABLE_FIND_PACKAGE_yaml-cpp=ON -DCMAKE_DISABLE_FIND_PACKAGE_Protobuf=ON)
run(${CMAKE_COMMAND} --build ${build})
run(${build}/consumer ${PREFIX}/${DATA_DIR}/quatasc/robots/irb140.urdf)
# COMPONENTS study (built with the simulation): a two-seed sweep of the installed task and
# its report, through the installed headers and libraries alone.
if(EXISTS ${PREFIX}/${LIB_DIR}/cmake/quatasc/quatasc_studyTargets.cmake)
  set(build ${CONSUMER_BUILD_DIR}/study)
  run(${CMAKE_COMMAND} -S ${CONSUMER_SOURCE_DIR} -B ${build} -G "${GENERATOR}" -DCONSUMER_SET=study
      -DCMAKE_BUILD_TYPE=${BUILD_TYPE} -DCMAKE_PREFIX_PATH=${PREFIX} -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF
      -DCMAKE_DISABLE_FIND_PACKAGE_Protobuf=ON)
  run(${CMAKE_COMMAND} --build ${build})
  run(${build}/consumer_study ${PREFIX}/${DATA_DIR}/quatasc/tasks/estop_insertion.yaml ${build}/report)
endif()
# Every built component and the umbrella header.
set(build ${CONSUMER_BUILD_DIR}/all)
run(${CMAKE_COMMAND} -S ${CONSUMER_SOURCE_DIR} -B ${build} -G "${GENERATOR}" -DCONSUMER_SET=all
    -DCMAKE_BUILD_TYPE=${BUILD_TYPE} -DCMAKE_PREFIX_PATH=${PREFIX} -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
run(${CMAKE_COMMAND} --build ${build})
run(${build}/consumer ${PREFIX}/${DATA_DIR}/quatasc/robots/irb140.urdf)
if(EXISTS ${build}/consumer_umbrella)
  run(${build}/consumer_umbrella ${PREFIX}/${DATA_DIR}/quatasc/tasks/estop_insertion.yaml)
endif()
# An installed program finds the installed data (<prefix>/share/quatasc beside its bin/),
# not the source tree's: quatasc-fk names the URDF it loaded.
if(EXISTS ${PREFIX}/bin/quatasc-fk)
  execute_process(COMMAND ${PREFIX}/bin/quatasc-fk OUTPUT_VARIABLE fk_out RESULT_VARIABLE rc)
  string(FIND "${fk_out}" "(${PREFIX}/${DATA_DIR}/quatasc/robots/irb140.urdf)" at)
  if(NOT rc EQUAL 0 OR at EQUAL -1)
    message(FATAL_ERROR "install.consumer: the installed quatasc-fk did not load the installed URDF (${rc}): ${fk_out}")
  endif()
endif()
# The Python package as installed (a path relative to the prefix: the default one).
if(PYTHON AND NOT IS_ABSOLUTE "${PYTHON_INSTALL_DIR}")
  set(site ${PREFIX}/${PYTHON_INSTALL_DIR})
  run(${CMAKE_COMMAND} -E env PYTHONPATH=${site} ${PYTHON} ${CMAKE_CURRENT_LIST_DIR}/check_python_package.py ${site}
      ${PREFIX}/${DATA_DIR}/quatasc/robots/irb140.urdf)
endif()
# With the viewer built, its bundle is installed where an installed program looks first
# (<prefix>/share/quatasc/viewer, beside its bin/), byte for byte the build's.
if(VIEWER_TEMPLATE)
  set(installed ${PREFIX}/${DATA_DIR}/quatasc/viewer/replay_template.html)
  if(NOT EXISTS ${installed})
    message(FATAL_ERROR "install.consumer: the viewer is built but ${installed} was not installed")
  endif()
  file(SHA256 ${installed} installed_hash)
  file(SHA256 ${VIEWER_TEMPLATE} built_hash)
  if(NOT installed_hash STREQUAL built_hash)
    message(FATAL_ERROR "install.consumer: ${installed} differs from the build's ${VIEWER_TEMPLATE}")
  endif()
endif()
