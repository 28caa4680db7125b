# A real Slurm: a one-node cluster from Debian's slurm-wlm started in a scratch folder, a
# 4-shard sweep through `quatasc-bench compare --slurm --wait`, its merge checked against a
# one-process sweep (slurm_cluster_test.sh). SKIPPED (exit 77) where the daemons cannot start
# (no Slurm installed, not root, a container without cgroups), with the reason in its output.
if(TARGET quatasc-bench)
  add_test(NAME slurm.cluster_sweep
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_cluster_test.sh $<TARGET_FILE:quatasc-bench>
                   ${PROJECT_BINARY_DIR}/test_runs/slurm_cluster)
  set_tests_properties(slurm.cluster_sweep PROPERTIES LABELS "slurm;study" SKIP_RETURN_CODE 77 TIMEOUT 300
                                                      RESOURCE_LOCK slurm_cluster)
endif()
