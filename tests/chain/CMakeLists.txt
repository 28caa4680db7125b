quatasc_add_gtest(chain_tests
  SOURCES builder_test.cpp jacobian_test.cpp jacobian_structure_test.cpp loop_closure_test.cpp
          loop_closure_fast_test.cpp singularity_test.cpp
  LIBS quatasc_chain LABELS chain)
quatasc_add_gtest(chain_no_allocation_test
  SOURCES no_allocation_test.cpp
  LIBS quatasc_chain LABELS chain)
