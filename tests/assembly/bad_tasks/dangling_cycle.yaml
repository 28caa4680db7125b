robot: {urdf: robot.urdf}
scene: scene.yaml
control: {period: 0.004}
frames:
  o1: {position: [0.5, 0, 0.1]}
chain:
  f1_f2:
    - translation: {name: z, axis: z}
    - quaternion: {name: Q}
outputs:
  - {name: z, coordinate: z}
  - {name: wx, angular_velocity: x}
gains:
  z: {position: 1.0, force: 0.001}
  wx: {position: 1.0, torque: 0.01}
states:
  - name: approach
    outputs:
      z: {mode: velocity, velocity: -0.01}
      wx: {mode: free}
    guards:
      - when: {force: {component: z, above: 2.0}}
        next: done
      - when: {time_in_state: {at_least: 1}}
        next: loop1
    timeout: 5
  - name: done
    terminal: success
  - name: loop1
    outputs: {z: {mode: free}, wx: {mode: free}}
    guards: [{when: {time_in_state: {at_least: 1}}, next: loop2}]
    timeout: 5
  - name: loop2
    outputs: {z: {mode: free}, wx: {mode: free}}
    guards: [{when: {time_in_state: {at_least: 1}}, next: loop1}]
    timeout: 5
