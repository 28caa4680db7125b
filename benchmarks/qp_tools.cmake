# quatasc-qp: solve one .qp file, or benchmark every backend on a folder of them
# (the Maros–Meszaros set in data/reference/maros_meszaros/).
add_executable(quatasc-qp
  ${CMAKE_CURRENT_LIST_DIR}/quatasc_qp.cpp
  ${CMAKE_CURRENT_LIST_DIR}/quatasc_qp_bench.cpp)
target_link_libraries(quatasc-qp PRIVATE quatasc_solvers quatasc_qp Boost::program_options quatasc_warnings)
target_compile_definitions(quatasc-qp PRIVATE QUATASC_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
install(TARGETS quatasc-qp RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
