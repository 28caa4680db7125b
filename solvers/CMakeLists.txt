# One folder, one target, one public header per QP backend (see qp/solver.hpp).
quatasc_add_library(quatasc_solver_pinv solver_pinv
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/pinv/pinv_solver.cpp
  PUBLIC_DEPS quatasc_qp)

file(GLOB QUATASC_ACTIVE_SET_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/active_set/*.cpp)
quatasc_add_library(quatasc_solver_active_set solver_active_set
  SOURCES ${QUATASC_ACTIVE_SET_SOURCES}
  PUBLIC_DEPS quatasc_qp)

pkg_check_modules(QUATASC_DEP_IPOPT REQUIRED IMPORTED_TARGET ipopt)
quatasc_add_library(quatasc_solver_ipopt solver_ipopt
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/ipopt/ipopt_solver.cpp
  PUBLIC_DEPS quatasc_qp
  PRIVATE_DEPS PkgConfig::QUATASC_DEP_IPOPT)

# The registry makes a backend from its name ("pinv", "active_set", "ipopt").
quatasc_add_library(quatasc_solvers solvers
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/registry/registry.cpp
  PUBLIC_DEPS quatasc_solver_pinv quatasc_solver_active_set quatasc_solver_ipopt)

# The hierarchical (lexicographic) QP as a cascade of QPs on a registry backend.
quatasc_add_library(quatasc_solver_hierarchy solver_hierarchy
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/hierarchy/hierarchy_solver.cpp
  PUBLIC_DEPS quatasc_solvers)
