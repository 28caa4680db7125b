# The scripted press of tests/assembly/adaptive_press_test.cpp: the upright button pressed
# on the case's top face, 40 mm beside the hole (its 11 mm radius clear of the hole's ring),
# first to 5 N, then the 10 N step whose settling time the test measures.
#
# A template: the test puts in the robot, a scene whose sensor and grasp stiffness it scales
# (with the physics step the scene's rule then requires) and the adaptive gain of z (or
# nothing: the fixed gain), in place of the three words between at signs below. Frames, chain and
# outputs are the shipped task's (data/tasks/estop_insertion.yaml).

version: 1
name: adaptive_press

robot:
  urdf: @URDF@
  base_link: base_link
  tip_link: tool0
  initial_q_deg: [0, 20, 20, 0, 50, 0]

scene: @SCENE@

control:
  period: 0.004
  solver: active_set
  weighting:
    diagonal: [10, 10, 10, 1, 1, 1]

limits:
  force: 50
  torque: 10
  joint_margin_deg: 5

frames:
  o1:
    position: [0.45, 0.0, 0.10]
    orientation: {euler: ZYX, angles_deg: [0, 0, 0]}
  o2:
    position: [0, 0, 0.035]
    orientation: identity

chain:
  o1_f1:
    - fixed: {position: [0.02, 0, 0]}
  f1_f2:
    - translation: {name: x, axis: x}
    - translation: {name: y, axis: y}
    - translation: {name: z, axis: z}
    - euler: {name: Q, sequence: ZYZ, coordinates: [phi, theta, psi]}
  f2_o2:
    - fixed:
        position: [0.030, 0, 0.092]
        orientation: {euler: ZYX, angles_deg: [0, 0, 180]}
        inverse: true

outputs:
  - {name: x, coordinate: x}
  - {name: y, coordinate: y}
  - {name: z, coordinate: z}
  - {name: wx, angular_velocity: x}
  - {name: wy, angular_velocity: y}
  - {name: wz, angular_velocity: z}

gains:
  x: {position: 2.0}
  y: {position: 2.0}
  z: {position: 2.0, force: 5.0e-4@ADAPTIVE@}   # the shipped task's gains: 5 rad/s on the 1e4 N/m spring
  wx: {position: 2.0}
  wy: {position: 2.0}

initial: go_to_start

states:
  - name: go_to_start
    outputs:
      x: {mode: position, position: -0.04}   # the tip 40 mm beside the hole centre, over the plain face
      y: {mode: position, position: 0.0}
      z: {mode: position, position: 0.008}   # 8 mm above the face: the tool sags 3.6 mm on the x0.25 spring (m g / k), and the tare must see it hang free
      wx: {mode: position}
      wy: {mode: position}
      wz: {mode: free}
    orientation: {euler: ZYZ, angles_deg: [-90, 0, 90]}  # upright: the end face flat on the face
    guards:
      - when:
          all:
            - reached: {output: x, tolerance: 0.0003}
            - reached: {output: y, tolerance: 0.0003}
            - reached: {output: z, tolerance: 0.0003}
            - orientation_reached: {tolerance_deg: 0.3}
        next: search
    timeout: 10.0

  - name: search
    actions: [tare]
    outputs:
      x: {mode: position, position: hold}
      y: {mode: position, position: hold}
      z: {mode: velocity, velocity: -0.004}  # 4 mm/s: the servo's 20 ms lag adds 0.08 mm, 3.2 N at 4e4 N/m
      wx: {mode: position}
      wy: {mode: position}
      wz: {mode: free, limit: 0.2}
    orientation: hold
    guards:
      - when: {force: {component: z, above: 3.0}}
        next: prepress
    timeout: 5.0

  - name: prepress
    outputs:
      x: {mode: position, position: hold}
      y: {mode: position, position: hold}
      z: {mode: force, force: 5.0}           # the estimate is made on the way from 3 to 5 N
      wx: {mode: position}
      wy: {mode: position}
      wz: {mode: free, limit: 0.2}
    orientation: hold
    guards:
      - when: {time_in_state: {at_least: 2.5}}
        next: press
    timeout: 5.0

  - name: press
    outputs:
      x: {mode: position, position: hold}
      y: {mode: position, position: hold}
      z: {mode: force, force: 10.0}          # the 10 N press: a 5 N step
      wx: {mode: position}
      wy: {mode: position}
      wz: {mode: free, limit: 0.2}
    orientation: hold
    guards:
      - when: {time_in_state: {at_least: 3.0}}
        next: done
    timeout: 5.0

  - name: done
    terminal: success
