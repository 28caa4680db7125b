# quatasc-fk on data/robots/panda.urdf (strict load) at two configurations whose flange pose
# follows by hand from Franka's modified DH table (docs/robots.md#robots-panda):
#   q = 0: the arm upright, flange at (a4 + a5 + a7, 0, d1 + d3 + d5 - d_flange)
#          = (88, 0, 926) mm, z down: Q = Rx(180 deg) = (0, 1, 0, 0).
#   q4 = -90 deg (the elbow, axis -y at (82.5, 0, 649) mm): the forearm vector (5.5, 0, 277)
#          turns +90 deg about y to (277, 0, -5.5): flange at (359.5, 0, 643.5) mm,
#          Q = Ry(90) Rx(180) = (0, 0.70711, 0, -0.70711).
# Run as  cmake -DFK=<quatasc-fk> -DURDF=<panda.urdf> -P fk_panda.cmake
function(expect_pose q expected)
  execute_process(COMMAND ${FK} --urdf ${URDF} --base panda_link0 --tip tool0 --strict --q ${q}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0 OR NOT err STREQUAL "" OR NOT out MATCHES "franka_panda: panda_link0 -> tool0, 7 joints")
    message(FATAL_ERROR "q = ${q}: exit ${rc}\nstdout:\n${out}\nstderr:\n${err}")
  endif()
  string(REGEX REPLACE " +" " " flat "${out}")
  string(FIND "${flat}" "${expected}" at)
  if(at LESS 0)
    message(FATAL_ERROR "q = ${q}: expected '${expected}' in\n${flat}")
  endif()
endfunction()
expect_pose(0,0,0,0,0,0,0 "p = [ 88.000 0.000 926.000] mm Q (w x y z) = [ 0.00000 1.00000 0.00000 0.00000]")
expect_pose(0,0,0,-1.5707963267948966,0,0,0
            "p = [ 359.500 0.000 643.500] mm Q (w x y z) = [ 0.00000 0.70711 0.00000 -0.70711]")
