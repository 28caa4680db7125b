# The tuner (quatasc::tune): its engine on toy objectives, task-file values by key path, the
# tuning file's errors, and one tiny real tune of the shipped task.
quatasc_add_gtest(study_tune_test
  SOURCES tune_test.cpp task_values_test.cpp tuning_file_test.cpp
  LIBS quatasc_tune
  LABELS study)
quatasc_add_gtest(study_tune_run_test
  SOURCES tune_run_test.cpp
  LIBS quatasc_tune
  LABELS study)
