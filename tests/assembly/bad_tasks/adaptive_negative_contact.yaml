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
  z: {position: 1.0, force: 5.0e-4, adaptive: {bandwidth_hz: 1, k_min: 1.0e3, k_max: 1.0e5, min_step: 1.0e-6, contact: -1}}
  wx: {position: 1.0, torque: 0.01}
states:
  - name: approach
    outputs:
      z: {mode: force, force: 5}
      wx: {mode: free}
    guards:
      - when: {force: {component: z, above: 2.0}}
        next: done
    timeout: 5
  - name: done
    terminal: success
