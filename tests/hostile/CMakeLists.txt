# Hostile inputs (issue 8): every program is run on every malformed or hostile file of its
# kind and must answer with one error line naming the file and a non-zero exit below 128,
# within a time limit, printing nothing on stdout (check_program.cmake):
#   quatasc-qp solve FILE          tests/hostile/qp/*.qp
#   quatasc-fk --urdf FILE         tests/hostile/urdf/*.urdf
#   quatasc-bench run --task FILE  tests/hostile/tasks/*.yaml, and through task-file copies
#                                  (generated) every scene (scene:) and URDF (robot.urdf:)
# Files in */accepted/ are well formed but extreme: the program may accept them, but must
# not crash, hang or print a NaN. Large, deep and binary inputs, a folder in place of a file
# and the task copies are written at test time by hostile_generate (fixed seeds); a
# "missing" file is one that does not exist. UTF-8 BOM and CRLF line endings are accepted by
# every reader: text_conventions_test checks that they parse to the same result.

add_executable(hostile_generate generate_hostile.cpp)
target_compile_features(hostile_generate PRIVATE cxx_std_17)
target_link_libraries(hostile_generate PRIVATE quatasc_warnings)

set(hostile_src ${CMAKE_CURRENT_SOURCE_DIR})
set(hostile_gen ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_test(NAME hostile.generate
  COMMAND hostile_generate ${hostile_src} ${QUATASC_TEST_DATA_DIR} ${hostile_gen})
set_tests_properties(hostile.generate PROPERTIES FIXTURES_SETUP quatasc_hostile_files LABELS hostile)

# Seconds a program may take on one file (a sanitized build is several times slower).
set(hostile_time_limit 20)
if(QUATASC_SANITIZE)
  set(hostile_time_limit 60)
endif()

# hostile_check(<test name> reject|survive <file the message must name> <program> <args>...)
function(hostile_check name expect file program)
  string(REPLACE ";" "|" args "${ARGN}")
  add_test(NAME hostile.${name}
    COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:${program}> -DARGS=${args} -DFILE=${file}
            -DEXPECT=${expect} -DTIME_LIMIT=${hostile_time_limit} -P ${hostile_src}/check_program.cmake)
  math(EXPR ctest_limit "${hostile_time_limit} + 30")
  set_tests_properties(hostile.${name} PROPERTIES
    TIMEOUT ${ctest_limit} LABELS hostile FIXTURES_REQUIRED quatasc_hostile_files)
endfunction()

# The files of one kind: committed ones, then the generated and missing ones by name.
function(hostile_files out kind ext)
  file(GLOB committed CONFIGURE_DEPENDS ${hostile_src}/${kind}/*${ext})
  set(files ${committed})
  foreach(name ${ARGN})
    list(APPEND files ${hostile_gen}/${kind}/${name}${ext})
  endforeach()
  set(${out} ${files} PARENT_SCOPE)
endfunction()

hostile_files(qp_files qp .qp binary huge_line folder missing)
hostile_files(urdf_files urdf .urdf binary deep_xml_100000 long_attribute folder missing)
hostile_files(task_files tasks .yaml binary deep_flow_10000 deep_map_10000 deep_not_100 states_20000
              oversize long_name folder missing)
hostile_files(scene_files scenes .yaml binary deep_flow_10000 folder missing)
file(GLOB qp_accepted CONFIGURE_DEPENDS ${hostile_src}/qp/accepted/*.qp)
file(GLOB urdf_accepted CONFIGURE_DEPENDS ${hostile_src}/urdf/accepted/*.urdf)

if(TARGET quatasc-qp)
  foreach(f ${qp_files})
    get_filename_component(stem ${f} NAME_WE)
    hostile_check(qp.${stem} reject ${f} quatasc-qp solve ${f})
  endforeach()
  foreach(f ${qp_accepted})
    get_filename_component(stem ${f} NAME_WE)
    hostile_check(qp.accepted.${stem} survive ${f} quatasc-qp solve ${f})
  endforeach()
endif()

if(TARGET quatasc-fk)
  foreach(f ${urdf_files})
    get_filename_component(stem ${f} NAME_WE)
    hostile_check(fk.${stem} reject ${f} quatasc-fk --urdf ${f})
  endforeach()
  foreach(f ${urdf_accepted})
    get_filename_component(stem ${f} NAME_WE)
    hostile_check(fk.accepted.${stem} survive ${f} quatasc-fk --urdf ${f})
  endforeach()
endif()

if(TARGET quatasc-bench)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/bench_out)
  foreach(f ${task_files})
    get_filename_component(stem ${f} NAME_WE)
    hostile_check(task.${stem} reject ${f} quatasc-bench run --task ${f} --out ${out}/task_${stem})
  endforeach()
  foreach(f ${scene_files})
    get_filename_component(stem ${f} NAME_WE)
    hostile_check(scene.${stem} reject ${f} quatasc-bench run --task ${hostile_gen}/scene_tasks/task_for_${stem}.yaml
                  --out ${out}/scene_${stem})
  endforeach()
  foreach(f ${urdf_files})
    get_filename_component(stem ${f} NAME_WE)
    hostile_check(robot.${stem} reject ${f} quatasc-bench run --task ${hostile_gen}/urdf_tasks/task_for_${stem}.yaml
                  --out ${out}/robot_${stem})
  endforeach()
endif()

# Known findings, reported to the owners of the parsers (issue 8) and disabled here until
# fixed, so that the suite stays green while ctest still lists them as "Disabled". Remove a
# name when its fix lands; the check then guards the fix.
set(hostile_known_findings
)
foreach(name ${hostile_known_findings})
  if(TEST hostile.${name})
    set_tests_properties(hostile.${name} PROPERTIES DISABLED TRUE)
  endif()
endforeach()

# In-process: BOM and CRLF variants of the valid data files parse to the same result.
quatasc_add_gtest(hostile_text_conventions_test
  SOURCES text_conventions_test.cpp
  LIBS quatasc_assembly quatasc_qp quatasc_urdf quatasc_sim
  LABELS hostile)
