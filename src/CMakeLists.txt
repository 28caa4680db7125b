# quatasc::core — geometry, robot model (kinematics, inertia), feature chains, task
# constraints, the QP data types and the per-sample controller. Eigen only.
# Sources are globbed per layer so each layer's folder is the single place to add a file.
file(GLOB QUATASC_CORE_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/geometry/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/robot/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/chain/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/task/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/qp/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/controller/*.cpp)
# The URDF loader is the one robot/ file that needs urdfdom: it is its own target.
list(FILTER QUATASC_CORE_SOURCES EXCLUDE REGEX ".*/robot/urdf_loader\\.cpp$")
quatasc_add_library(quatasc_core core
  SOURCES ${QUATASC_CORE_SOURCES}
  PUBLIC_DEPS Eigen3::Eigen)

pkg_check_modules(QUATASC_DEP_URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
quatasc_add_library(quatasc_urdf urdf
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/robot/urdf_loader.cpp
  PUBLIC_DEPS quatasc_core
  PRIVATE_DEPS PkgConfig::QUATASC_DEP_URDFDOM)

# quatasc::sim — Bullet (double precision) contact scene, servo and F/T sensor models.
find_package(yaml-cpp REQUIRED)
pkg_check_modules(QUATASC_DEP_BULLET REQUIRED IMPORTED_TARGET bullet-float64)
file(GLOB QUATASC_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sim/*.cpp)
quatasc_add_library(quatasc_sim sim
  SOURCES ${QUATASC_SIM_SOURCES}
  PUBLIC_DEPS quatasc_core
  PRIVATE_DEPS PkgConfig::QUATASC_DEP_BULLET yaml-cpp)

# quatasc::assembly — task files (YAML), state machine, scenario runner, logs.
file(GLOB QUATASC_ASSEMBLY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/assembly/*.cpp)
quatasc_add_library(quatasc_assembly assembly
  SOURCES ${QUATASC_ASSEMBLY_SOURCES}
  PUBLIC_DEPS quatasc_core quatasc_urdf quatasc_solvers quatasc_sim
  PRIVATE_DEPS yaml-cpp)
