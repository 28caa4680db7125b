# One folder, one target, one public header per QP backend (see qp/solver.hpp); all in the
# package component `solvers`. Ipopt is optional (QUATASC_WITH_IPOPT): without it the registry
# offers pinv and active_set only.
set(QUATASC_COMPONENT solvers)
quatasc_add_library(quatasc_solver_pinv solver_pinv
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/pinv/pinv_solver.cpp
  PUBLIC_DEPS quatasc_qp)

file(GLOB QUATASC_ACTIVE_SET_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/active_set/*.cpp)
quatasc_add_library(quatasc_solver_active_set solver_active_set
  SOURCES ${QUATASC_ACTIVE_SET_SOURCES}
  PUBLIC_DEPS quatasc_qp)

set(QUATASC_BACKENDS quatasc_solver_pinv quatasc_solver_active_set)
if(QUATASC_WITH_IPOPT)
  list(APPEND QUATASC_BACKENDS quatasc_solver_ipopt)
  pkg_check_modules(QUATASC_DEP_IPOPT REQUIRED IMPORTED_TARGET ipopt)
  quatasc_add_library(quatasc_solver_ipopt solver_ipopt
    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/ipopt/ipopt_solver.cpp
    PUBLIC_DEPS quatasc_qp
    PRIVATE_DEPS PkgConfig::QUATASC_DEP_IPOPT)
endif()

# The registry makes a backend from its name ("pinv", "active_set", "ipopt"); the
# hierarchical (lexicographic) QP, a cascade of QPs on a registry backend, lives beside it.
quatasc_add_library(quatasc_solvers solvers
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/registry/registry.cpp
          ${CMAKE_CURRENT_SOURCE_DIR}/hierarchy/hierarchy_solver.cpp
          ${CMAKE_CURRENT_SOURCE_DIR}/hierarchy/null_space_path.cpp
  PUBLIC_DEPS ${QUATASC_BACKENDS})
if(QUATASC_WITH_IPOPT)
  target_compile_definitions(quatasc_solvers PRIVATE QUATASC_WITH_IPOPT=1)
endif()
