# Research programs as they would use an installed quatasc, one configuration per component
# set (CONSUMER_SET, run by ../run_consumer.cmake):
#   core     find_package(quatasc COMPONENTS core): Eigen alone (the other packages' finds are
#            disabled by the test, and no other component's target may appear); consumer_core;
#   urdf     COMPONENTS core urdf: `consumer` loads the installed IRB140 URDF;
#   study    COMPONENTS study (with what it stands on, not hardware): `consumer_study` runs a
#            two-seed sweep of the installed task and writes its report;
#   all      find_package(quatasc) (every built component): `consumer` and `consumer_umbrella`,
#            which includes only <quatasc/quatasc.hpp> and links quatasc::quatasc.
cmake_minimum_required(VERSION 3.20)
project(quatasc_consumer LANGUAGES CXX)

set(CONSUMER_SET all CACHE STRING "core | urdf | study | all")

if(CONSUMER_SET STREQUAL "core")
  find_package(quatasc REQUIRED COMPONENTS core)
  foreach(other urdf solvers sim assembly hardware quatasc)
    if(TARGET quatasc::${other})
      message(FATAL_ERROR "COMPONENTS core defined quatasc::${other}")
    endif()
  endforeach()
  add_executable(consumer_core core.cpp)
  target_link_libraries(consumer_core PRIVATE quatasc::core)
elseif(CONSUMER_SET STREQUAL "urdf")
  find_package(quatasc REQUIRED COMPONENTS core urdf)
  foreach(other solvers sim assembly hardware quatasc)
    if(TARGET quatasc::${other})
      message(FATAL_ERROR "COMPONENTS core urdf defined quatasc::${other}")
    endif()
  endforeach()
  add_executable(consumer main.cpp)
  target_link_libraries(consumer PRIVATE quatasc::core quatasc::urdf)
elseif(CONSUMER_SET STREQUAL "study")
  find_package(quatasc REQUIRED COMPONENTS study)
  foreach(other hardware quatasc)
    if(TARGET quatasc::${other})
      message(FATAL_ERROR "COMPONENTS study defined quatasc::${other}")
    endif()
  endforeach()
  add_executable(consumer_study study.cpp)
  target_link_libraries(consumer_study PRIVATE quatasc::study)
else()
  find_package(quatasc REQUIRED)
  if(NOT EXISTS "${quatasc_DATA_DIR}/tasks/estop_insertion.yaml")
    message(FATAL_ERROR "quatasc_DATA_DIR='${quatasc_DATA_DIR}' lacks tasks/estop_insertion.yaml")
  endif()
  add_executable(consumer main.cpp)
  target_link_libraries(consumer PRIVATE quatasc::core quatasc::urdf)
  if(TARGET quatasc::assembly)
    add_executable(consumer_umbrella umbrella.cpp)
    target_link_libraries(consumer_umbrella PRIVATE quatasc::quatasc)
  endif()
endif()
