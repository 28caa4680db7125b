# quatasc — the e-stop button insertion scene for the Franka Emika Panda
# (data/robots/panda.urdf, task data/tasks/estop_insertion_panda.yaml). The case, button,
# gripper, sensor and simulation are those of the IRB140's scene data/scenes/estop.yaml,
# figure for figure: only the robot's mounting comment and the servo's acceleration limits
# (seven joints) differ. The case 0.45 m in front of axis 1, top face 0.10 m up, is well
# inside the Panda's 855 mm reach: the flange is 0.22 m up at the start pose, and the start,
# inserted and released poses are reachable 5 deg (the task's joint margin) inside every
# joint limit (tests/assembly/estop_consistency_test.cpp).
#
# Units: SI (m, kg, s, N, N m, rad); keys say the unit. Angles only in keys ending _deg.
# Poses are given as <name>_xyz_m and <name>_rpy_deg with URDF's convention
# R = Rz(yaw) Ry(pitch) Rx(roll).
# Frames (include/quatasc/sim/scene_config.hpp): W world, C case (o1: centre of the top
# face, z up), H hole (f1), F flange (tool0), S sensor (= undeflected gripper base G, o2),
# T button tip (f2: centre of the body's end face, z along the axis towards the head).
# Every key is required; unknown keys are errors.
# Where a figure is not a published one it is an estimate, marked (est.).

world:
  robot_base_xyz_m: [0.0, 0.0, 0.0]       # the Panda's panda_link0 in the world (on the table)
  robot_base_rpy_deg: [0.0, 0.0, 0.0]

case:                                     # the yellow case: hollow box, hole in its top plate
  nominal_xyz_m: [0.45, 0.0, 0.10]        # nominal pose of C (what the controller knows)
  nominal_rpy_deg: [0.0, 0.0, 0.0]
  outer_size_m: [0.12, 0.08, 0.06]        # x, y, z of the box (est.); top face at z_C = 0
  top_thickness_m: 0.004                  # panel thickness = length of the hole (est.)
  wall_thickness_m: 0.004                 # side walls and bottom (est.)
  hole_center_m: [0.02, 0.0]              # hole centre in C: off-centre, so case yaw moves it
  hole_diameter_m: 0.0223                 # standard mounting hole of a 22 mm device
  # How the plate around the hole collides with the button: analytic (one plate-with-bore
  # shape, its own contact algorithm: the button's few true contacts; ~40x real time) or
  # wedges (the reference: convex prisms, as many as the next key says, Bullet's GJK per
  # wedge; ~3x real time; the studies stored before 2026-12-22 ran it with baumgarte recovery).
  hole_model: analytic
  hole_wedges: 64                         # convex wedges around the hole (recipe: 64; wedges model only)
  wedge_ring_width_m: 0.008               # radial extent of the ring (wedges or analytic plate) beyond the hole
  margin_m: 0.0001                        # Bullet collision margin, compensated in the geometry
  friction: 0.3                           # Coulomb coefficient button/case (est., PBT plastics)

button:                                   # the red button (rotationally symmetric)
  body_diameter_m: 0.0220                 # standard 22 mm device
  body_length_m: 0.020                    # tip face to the underside of the head (est.)
  head_diameter_m: 0.030                  # rests on the case when fully inserted (est.)
  head_length_m: 0.012                    # (est.)
  mass_kg: 0.030                          # (est.)
  margin_m: 0.0001
  friction: 1.0                           # multiplies the partner's coefficient (Bullet's rule)

gripper:                                  # rigid parts carried by the sensor, in G (z_G away from the flange)
  parts:
    - name: mount                         # adapter plate on the sensor's tool face (est.)
      size_m: [0.080, 0.080, 0.015]
      center_m: [0.0, 0.0, 0.0075]
      mass_kg: 0.40
    - name: finger_block                  # gripper housing + fingers on the button's head, off the flange axis (est.)
      size_m: [0.040, 0.040, 0.045]       # narrow around the button axis, so a 36 deg tilt keeps it off the case
      center_m: [0.030, 0.0, 0.0375]
      mass_kg: 0.50
  margin_m: 0.0001
  friction: 0.5                           # gripper on button / case, times the partner's (est.)
  # Nominal grasp: button tip T in G. The button axis is parallel to the flange axis but
  # 30 mm off it, so the redundant rotation about the button axis moves the wrist (paper §4).
  grasp_xyz_m: [0.030, 0.0, 0.092]        # 0.060 to the head's top + 0.012 head + 0.020 body
  grasp_rpy_deg: [180.0, 0.0, 0.0]        # z_T points back towards the flange

sensor:                                   # wrist F/T sensor and the compliance of sensor + gripper + grasp
  flange_to_sensor_xyz_m: [0.0, 0.0, 0.035]   # sensor thickness (est.)
  flange_to_sensor_rpy_deg: [0.0, 0.0, 0.0]
  linear_stiffness_N_m: [1.0e4, 1.0e4, 1.0e4]      # series stiffness (recipe: 1e4–1e5)
  # The grasp of the plastic button is the softest link (est.); with this tool inertia it
  # also keeps omega = 459 rad/s, so dt = 0.5 ms <= 0.25/omega = 0.52 ms (validated on load).
  angular_stiffness_Nm_rad: [100.0, 100.0, 100.0]
  damping_ratio: 0.7                      # per axis
  lowpass_time_constant_s: 0.002          # first-order filter at the control rate (0 = off)
  bias_force_N: [0.05, -0.03, 0.08]       # offset a real tare leaves (est.)
  bias_torque_Nm: [0.001, 0.002, -0.001]
  noise_force_stddev_N: [0.2, 0.2, 0.2]   # white noise per control sample (facts: a few tenths of a N)
  noise_torque_stddev_Nm: [0.003, 0.003, 0.003]
  payload_compensation: true              # subtract the nominal payload's gravity at the current orientation

servo:                                    # kinematic Panda: velocity limits come from the URDF
  time_constant_s: 0.02                   # first-order lag of the joint velocity (est.)
  # Franka's published joint acceleration limits (docs/robots.md#robots-panda: treat as est.)
  acceleration_limit_rad_s2: [15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0]

simulation:
  gravity_m_s2: 9.81
  control_period_s: 0.004                 # 250 Hz, as ABB's external motion interfaces
  substeps_per_control_period: 8          # physics step 0.5 ms; must be <= 0.25/omega of the sensor spring
  solver_iterations: 50                   # recipe: 10 gave 0.3 N spread in edge contact
  solver_converged_velocity_m_s: 1.0e-5   # a pass that changes no row's velocity more ends the iterations (0: only an exact repeat; why 1e-5: docs/performance.md#solver-stop)
  solver_extrapolation_every_passes: 0     # 4: extrapolate the rows' impulses after every 4 passes, 9 % fewer instructions, physics within the stop (why 0: docs/performance.md#extrapolated-passes)
  contact_erp: 0.2
  penetration_recovery: split_impulse     # the analytic hole model needs it; baumgarte for the wedges (`docs/task_files.md#penetration-recovery`)
  settle_time_s: 0.3                      # free-hanging settling before the tare
  contact_breaking_threshold_m: 0.0005    # pairs within this get contact points (Bullet's default ~2 mm here)
  contact_processing_threshold_m: 0.0001  # points within this reach the solver (speculative contacts)

uncertainty:                              # true = nominal + uniform perturbation within +-half range
  seed: 1
  case_xy_half_range_m: [0.002, 0.002]    # in C
  case_yaw_half_range_deg: 2.0            # about z_C through C's origin
  grasp_xy_half_range_m: [0.0005, 0.0005] # in G
  grasp_yaw_half_range_deg: 1.0           # about z_G through G's origin
  case_tilt_half_range_deg: 0.0           # roll and pitch of C (the case lies flat; --case-tilt sets one)
  sensor_bias_force_half_range_N: [0.5, 0.5, 0.5]       # bias a real tare leaves, added to sensor.bias_force_N
  sensor_bias_torque_half_range_Nm: [0.01, 0.01, 0.01]  # (est.)
