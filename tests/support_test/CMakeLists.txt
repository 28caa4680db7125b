# Guard tests of the shared test support: the allocation counter must see every kind of
# heap allocation the no-allocation tests rely on (Eigen's malloc above all), or those
# tests could not fail.
find_package(yaml-cpp REQUIRED)
quatasc_add_gtest(support_allocation_counter_test
  SOURCES allocation_counter_test.cpp
  LIBS quatasc_qp yaml-cpp Threads::Threads
  LABELS support)
