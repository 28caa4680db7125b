# The per-sample pipeline (controller/controller.hpp) on the e-stop task built with
# TaskBuilder (tests/task/estop_fixture.hpp).
quatasc_add_gtest(controller_fallback_test
  SOURCES fallback_test.cpp
  LIBS quatasc_controller quatasc_solvers quatasc_urdf
  LABELS controller)
