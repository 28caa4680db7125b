# The Python module's tests (pytest), one ctest test per test file so that ctest runs them
# in parallel. They import quatasc from <build>/python and find the programs they compare
# with (quatasc-bench, quatasc-qp, the kinematics reference below) through the environment.
if(NOT TARGET quatasc_python)
  return()
endif()

# FK, Jacobian and inertia of the C++ library at a given q, for test_robot.py.
add_executable(quatasc-python-kinematics-reference ${CMAKE_CURRENT_SOURCE_DIR}/kinematics_reference.cpp)
target_link_libraries(quatasc-python-kinematics-reference PRIVATE quatasc_urdf quatasc_warnings)

# The toy extension (tests/benchmarks/toy_extension.cpp) that test_extension.py loads.
set(toy_extension "")
if(TARGET quatasc_toy_extension)
  set(toy_extension "QUATASC_TOY_EXTENSION=$<TARGET_FILE:quatasc_toy_extension>")
endif()

file(GLOB QUATASC_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(test_file ${QUATASC_PYTHON_TESTS})
  get_filename_component(name ${test_file} NAME_WE)
  add_test(NAME python.${name}
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test_file}
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(python.${name} PROPERTIES
    LABELS python TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;QUATASC_SOURCE_DIR=${PROJECT_SOURCE_DIR};QUATASC_BUILD_DIR=${PROJECT_BINARY_DIR};QUATASC_SHARED_DIR=${QUATASC_SHARED_DIR};QUATASC_KINEMATICS_REFERENCE=$<TARGET_FILE:quatasc-python-kinematics-reference>;${toy_extension}")
endforeach()
# The simulated runs (assembly, examples) need the sim label too, as the C++ runner tests.
foreach(name test_assembly test_examples)
  if(TEST python.${name})
    set_tests_properties(python.${name} PROPERTIES LABELS "python;sim")
  endif()
endforeach()
