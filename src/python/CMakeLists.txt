# The Python module `quatasc` (pybind11): one compiled extension, quatasc/_quatasc*.so, whose
# submodules robot, geometry, qp, controller and assembly mirror the C++ layers, and the
# package's __init__.py. Built into <build>/python/quatasc/ so that
# `<build>/python/python -c "import quatasc"` works from the build tree;
# `cmake --install` puts the package into the system python3's dist-packages.

# The interpreter the module is built for: Debian's /usr/bin/python3 (the one python3-numpy,
# python3-pytest and pybind11-dev are installed for) unless -DPython3_EXECUTABLE=... says
# otherwise, even when another python3 (pyenv, conda) comes first in PATH.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the quatasc module")
endif()
find_package(Python3 3.8 REQUIRED COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG REQUIRED)

set(QUATASC_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/quatasc)

pybind11_add_module(quatasc_python MODULE
  ${CMAKE_CURRENT_SOURCE_DIR}/module.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/numpy_args.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/geometry.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/robot.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/qp.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/controller.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/chain_builders.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/assembly.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/study.cpp)
target_link_libraries(quatasc_python PRIVATE quatasc_core quatasc_urdf quatasc_solvers quatasc_sim quatasc_assembly
                                             quatasc_study quatasc_warnings)
target_compile_definitions(quatasc_python PRIVATE QUATASC_VERSION="${PROJECT_VERSION}")
set_target_properties(quatasc_python PROPERTIES
  OUTPUT_NAME _quatasc
  LIBRARY_OUTPUT_DIRECTORY ${QUATASC_PYTHON_PACKAGE_DIR})

# <build>/python/python: the interpreter above with this build's package on PYTHONPATH (the
# commands of examples/ and the README run it). __init__.py names both when another
# interpreter imports the package.
set(QUATASC_PYTHON_BUILD_DIR ${PROJECT_BINARY_DIR}/python)
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/python.in ${QUATASC_PYTHON_BUILD_DIR}/python @ONLY
  FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/quatasc/__init__.py.in ${QUATASC_PYTHON_PACKAGE_DIR}/__init__.py @ONLY)

# Where the system's python3 finds packages installed under CMAKE_INSTALL_PREFIX
# (python_install_dir.py; Debian: /usr/local/lib/python3.X/dist-packages for the default
# prefix). Override with -DQUATASC_PYTHON_INSTALL_DIR=...
if(NOT QUATASC_PYTHON_INSTALL_DIR)
  execute_process(
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python_install_dir.py ${CMAKE_INSTALL_PREFIX}
    OUTPUT_VARIABLE QUATASC_PYTHON_INSTALL_DIR OUTPUT_STRIP_TRAILING_WHITESPACE COMMAND_ERROR_IS_FATAL ANY)
endif()
set(QUATASC_PYTHON_INSTALL_DIR ${QUATASC_PYTHON_INSTALL_DIR} CACHE PATH "Where cmake --install puts the quatasc package")
install(TARGETS quatasc_python LIBRARY DESTINATION ${QUATASC_PYTHON_INSTALL_DIR}/quatasc)
install(FILES ${QUATASC_PYTHON_PACKAGE_DIR}/__init__.py DESTINATION ${QUATASC_PYTHON_INSTALL_DIR}/quatasc)
