# The hierarchical QP (solvers/hierarchy/): the cascade against independent references,
# one of which (and the ipopt cascade) needs the Ipopt backend (QUATASC_WITH_IPOPT).
if(NOT TARGET quatasc_solver_ipopt)
  return()
endif()
add_library(quatasc_test_hierarchy STATIC random_hierarchy.cpp hierarchy_reference.cpp)
target_include_directories(quatasc_test_hierarchy PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(quatasc_test_hierarchy PUBLIC quatasc_qp quatasc_solver_ipopt PRIVATE quatasc_warnings)

quatasc_add_gtest(hierarchy_solver_test
  SOURCES hierarchy_solver_test.cpp
  LIBS quatasc_solvers quatasc_test_hierarchy
  LABELS solvers)
quatasc_add_gtest(hierarchy_null_space_path_test
  SOURCES null_space_path_test.cpp
  LIBS quatasc_solvers quatasc_test_hierarchy
  LABELS solvers)

# Writes the hierarchy .qp files of data/reference/hierarchy/ (run by hand, see data/reference/hierarchy/README.md).
add_executable(quatasc-generate-hierarchies generate_hierarchies.cpp)
target_link_libraries(quatasc-generate-hierarchies PRIVATE quatasc_test_hierarchy quatasc_warnings)
