# quatasc::study: the statistics against SciPy, and sweeps with their reports, shards and
# merges on tiny grids (simulated runs: label sim too).

# The comparison statistics (Wilson, Newcombe, Wilcoxon, Hodges–Lehmann) against SciPy
# reference values (statistics_reference.py computes them).
quatasc_add_gtest(study_statistics_test
  SOURCES statistics_test.cpp
  LIBS quatasc_study
  LABELS study)

quatasc_add_gtest(study_compare_test
  SOURCES compare_test.cpp
  LIBS quatasc_study
  LABELS "study;sim")

# The redundancy axis with the criteria (two simulated runs).
quatasc_add_gtest(study_redundancy_axis_test
  SOURCES redundancy_axis_test.cpp
  LIBS quatasc_study
  LABELS "study;sim")

# The study API: validate()'s messages, threads = processes, library = `quatasc-bench compare`.
if(TARGET quatasc-bench)
  quatasc_add_gtest(study_api_test
    SOURCES study_api_test.cpp
    LIBS quatasc_study
    LABELS "study;sim")
  if(TARGET study_api_test)
    target_compile_definitions(study_api_test PRIVATE QUATASC_BENCH_PROGRAM="$<TARGET_FILE:quatasc-bench>")
    add_dependencies(study_api_test quatasc-bench)
  endif()
endif()

# The tuner: its engine on toy objectives, task-file values by key path, the tuning file's
# errors, and one tiny real tune of the shipped task.
quatasc_add_gtest(study_tune_test
  SOURCES tune_test.cpp task_values_test.cpp tuning_file_test.cpp
  LIBS quatasc_study
  LABELS study)
quatasc_add_gtest(study_tune_run_test
  SOURCES tune_run_test.cpp
  LIBS quatasc_study
  LABELS "study;sim")

# Sweeps that lose nothing: kill (SIGKILL) and resume, a cut-short row, a segfaulting child
# retried then reported as a crash, merge refusing mismatched shards (issue 31).
if(TARGET quatasc-bench)
  quatasc_add_gtest(study_resume_test
    SOURCES resume_test.cpp
    LIBS quatasc_study
    LABELS "study;sim")
  if(TARGET study_resume_test)
    target_compile_definitions(study_resume_test PRIVATE QUATASC_BENCH_PROGRAM="$<TARGET_FILE:quatasc-bench>")
    add_dependencies(study_resume_test quatasc-bench)
  endif()
endif()

# The build's commit, read at every build (cmake/build_commit.cmake): new commits, edits,
# outside git, and the built program's sweep.csv / compare.json (one simulated run).
if(TARGET quatasc-bench)
  add_test(NAME study.build_commit
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/build_commit_test.sh ${PROJECT_SOURCE_DIR}/cmake/build_commit.cmake
                   $<TARGET_FILE:quatasc-bench> ${PROJECT_SOURCE_DIR})
  set_tests_properties(study.build_commit PROPERTIES LABELS "study;sim" TIMEOUT 120)
endif()
