# quatasc-bench compare / merge on a tiny grid (simulated runs: label sim too).
if(TARGET quatasc_bench_lib)
  quatasc_add_gtest(bench_compare_test
    SOURCES compare_test.cpp
    LIBS quatasc_bench_lib
    LABELS "benchmarks;sim")
endif()
