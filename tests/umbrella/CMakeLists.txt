# The umbrella header <quatasc/quatasc.hpp>: a program that includes nothing else uses
# every layer, and the header lists every public header of the source tree.
quatasc_add_gtest(umbrella_test
  SOURCES umbrella_test.cpp
  LIBS quatasc::quatasc
  LABELS umbrella)
target_compile_definitions(umbrella_test PRIVATE QUATASC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
