# The emergency-stop button insertion of Stolt et al., §4 (the paper's experiment).
#
# Units are SI (m, rad, s, N, N m); degrees only in keys ending in _deg.
# Frames (as the scene file data/scenes/estop.yaml names them):
#   o1  the yellow case: origin at the centre of its top face, z up out of the hole
#   f1  the hole centre on the top face, with o1's orientation
#   f2  the button tip: centre of the end face, z along the symmetry axis towards the head
#   o2  the gripper base, with the flange's orientation (fixed to the flange)
# Feature coordinates f1 -> f2: x, y, z along the f1 axes, then ZYZ (phi, theta, psi),
# which the library runs as one quaternion Q (the paper's §4.1); psi, the rotation about
# the button axis, is the redundant direction and is no output.
# Forces are those the environment exerts on the tool, along the f1 axes; pressing the
# button down into the case reads F_z > 0. Torques are about the f2 axes at the tip.

version: 1
name: estop_insertion
description: Insert a 22 mm emergency-stop button into a 22.3 mm hole (Stolt et al. 2012, §4.3)

robot:
  urdf: ../../../data/robots/irb140.urdf
  base_link: base_link
  tip_link: tool0                    # the flange; o2 is fixed to it
  initial_q_deg: [0, 20, 20, 0, 50, 0]  # tool pointing down about 0.15 m above the case: state 1 has a short, slow approach

scene: ../../../data/scenes/estop.yaml

control:
  period: 0.004                      # 250 Hz, the rate of the paper's controller (and of ABB's external interface)
  solver: active_set                 # the real-time QP backend
  weighting:
    diagonal: [10, 10, 10, 1, 1, 1]  # eq. (14): move the wrist (joints 4-6) rather than the base joints

limits:
  force: 50                          # [N] safe stop above it: 5x the 10 N pressing force, above the 40 N the tests allow
  torque: 10                         # [N m] safe stop above it: the jam at the start of reorientation peaks at 5.2 N m (nominal run); a real jam goes well beyond
  joint_margin_deg: 5                # velocity dampers act within 5 deg of a joint limit

frames:
  # The controller's nominal model; each figure is the scene file's nominal one (checked
  # by tests/assembly/estop_consistency_test.cpp), the true case pose may be perturbed.
  o1:                                # the case C in the world (scene: case.nominal_*)
    position: [0.45, 0.0, 0.10]      # 0.45 m in front of axis 1, top face 0.10 m up: the wrist is neither stretched nor folded
    orientation: {euler: ZYX, angles_deg: [0, 0, 0]}  # case edges along the world axes
  o2:                                # gripper base G in the flange (tool0) frame (scene: sensor.flange_to_sensor_*)
    position: [0, 0, 0.035]          # on the tool face of the 35 mm F/T sensor
    orientation: identity            # the paper: o2 has the flange's orientation

chain:
  o1_f1:
    - fixed: {position: [0.02, 0, 0]}  # the hole centre, 20 mm off the case centre (scene: case.hole_center_m)
  f1_f2:
    - translation: {name: x, axis: x}  # tip position along the f1 axes [m]
    - translation: {name: y, axis: y}
    - translation: {name: z, axis: z}
    - euler: {name: Q, sequence: ZYZ, coordinates: [phi, theta, psi]}  # run as one quaternion Q
  f2_o2:
    # The grasp, written as the button tip in the gripper base (scene: gripper.grasp_*)
    # and inverted by the reader. The button axis is parallel to the flange axis but 30 mm
    # off it, so it is not the joint-6 axis and the redundant rotation psi moves the wrist.
    - fixed:
        position: [0.030, 0, 0.092]                        # 60 mm to the head's top + 12 mm head + 20 mm body
        orientation: {euler: ZYX, angles_deg: [0, 0, 180]}  # R_z(0) R_y(0) R_x(180 deg): z_f2 points back to the flange
        inverse: true

outputs:                      