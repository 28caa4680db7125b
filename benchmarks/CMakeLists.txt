# Programs (quatasc-bench, quatasc-qp) and Google Benchmark micro-benchmarks.
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
find_package(benchmark REQUIRED)
file(GLOB QUATASC_BENCH_PARTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(part ${QUATASC_BENCH_PARTS})
  include(${part})
endforeach()
