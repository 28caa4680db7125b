# A short, bounded fuzz run in the test suite: each target's replay driver (built in
# benchmarks/fuzz_targets.cmake with any compiler) feeds its seed corpus here, then a fixed
# number of seeded byte-level mutations (deterministic: a failure names the mutation and
# `--seed 1 --mutations <index+1>` reproduces it). Only the exception types a parser
# documents may escape it; a crash, sanitizer report or other exception fails the test.
# Real libFuzzer runs use the same targets and corpora (`docs/testing.md#fuzzing`).
set(fuzz_mutations_task_file 3000)
set(fuzz_mutations_qp_file 20000)
if(QUATASC_SANITIZE)
  set(fuzz_mutations_task_file 500)
  set(fuzz_mutations_qp_file 3000)
endif()
foreach(target task_file qp_file)
  if(TARGET fuzz_replay_${target})
    add_test(NAME fuzz.replay.${target}
      COMMAND fuzz_replay_${target} --seed 1 --mutations ${fuzz_mutations_${target}} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target}
      WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(fuzz.replay.${target} PROPERTIES LABELS fuzz TIMEOUT 300)
  endif()
endforeach()
