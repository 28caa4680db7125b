# Programs (quatasc-bench, quatasc-qp) and Google Benchmark micro-benchmarks.
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
find_package(benchmark REQUIRED)
file(GLOB QUATASC_BENCH_PARTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(part ${QUATASC_BENCH_PARTS})
  # A part that links the simulation or the assembly layer is left out without them
  # (QUATASC_WITH_SIM=OFF): quatasc-bench, the sim and controller benches, the fuzz targets.
  file(READ ${part} part_text)
  if(NOT QUATASC_WITH_SIM AND part_text MATCHES "quatasc_(sim|assembly)[ )\n]")
    get_filename_component(part_name ${part} NAME)
    message(STATUS "benchmarks/${part_name} left out: QUATASC_WITH_SIM is OFF")
    continue()
  endif()
  include(${part})
endforeach()
