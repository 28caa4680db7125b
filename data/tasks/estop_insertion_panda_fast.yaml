# Tuned by quatasc 0.1.0 (quatasc-bench tune, build commit 4dd39073e7eefce867277b9c3f17d31281625cfc) on 2026-12-24 15:21 UTC from
#   task file   data/tasks/estop_insertion_panda_retry.yaml
#   tuning file data/tuning/estop_fast_panda.yaml
#   tuning seeds 8501-8520, confirmation seeds 9701-9800
#   runs active_set, paper, quaternion, uncertainty scale 1.25
#   runs active_set, inertia, quaternion, uncertainty scale 1.25
# Tuned values:
#   gains.x.position, gains.y.position, gains.z.position: 2 -> 6.840333081671599 (started from 5.463865498818545)
#   gains.wx.position, gains.wy.position: 2 -> 12.67077346273424 (started from 15.408398395016189)
#   states.search.outputs.z.velocity: -0.01 -> -0.05 (started from -0.029827449993498657)
#   states.spiral.guards.0.when.output.below: 0.003 -> 0.0045 (started from 0.00375)
#   states.spiral.guards.1.when.force.above: 15 -> 8 (started from 11.175)
#   states.centre.guards.0.when.any.0.all.2.time_in_state.at_least, states.retry_centre.guards.0.when.any.0.all.2.time_in_state.at_least: 0.5 -> 1.3748180334828717 (started from 1.0729430334828713)
#   states.centre.guards.0.when.any.1.time_in_state.at_least, states.retry_centre.guards.0.when.any.1.time_in_state.at_least: 3 -> 0.3 (started from 0.5)
#   states.centre.outputs.x.gain, states.retry_centre.outputs.x.gain: 5e-04 -> 0.029999999999999995 (started from 0.01)
#   states.reorient.outputs.y.force: 2 -> 8 (started from 6.4)
#   states.retry_reorient.outputs.y.force: -2 -> -5.2 (started from -6.4)
#   states.reorient.outputs.wx.gain, states.reorient.outputs.wy.gain, states.retry_reorient.outputs.wx.gain, states.retry_reorient.outputs.wy.gain: 0.5 -> 1.2430031879319146 (started from 1.2430031879319146)
#   states.reorient.outputs.wz.limit, states.retry_reorient.outputs.wz.limit: 0.2 -> 0.5999999999999999 (started from 0.6)
#   states.align.outputs.z.gain, states.retry_align.outputs.z.gain: 5e-04 -> 0.0020000000000000005 (started from 0.002)
#   states.align.guards.1.when.all.0.time_in_state.at_least: 1 -> 1
#   states.release.outputs.z.velocity: 0.02 -> 0.10000000000000002 (started from 0.1)
# The comments below are the source's: beside a tuned number they describe its old value.
#
# The Panda's e-stop task (data/tasks/estop_insertion_panda.yaml) with the IRB140 fast task's
# stage-2 structure, by hand: the recovery after 'align' (retry_tilt, retry_centre,
# retry_reorient, retry_align) and the spiral's guard for a rim caught on the hole's wall
# (data/tasks/estop_insertion_fast_retry.yaml says why), with its two later changes: the
# centring's x force gain written out for the tuner, and a recovery that tilts and leans
# towards +y. data/tuning/estop_fast_panda.yaml tunes it into
# data/tasks/estop_insertion_panda_fast.yaml.
#
# The emergency-stop button insertion of Stolt et al., §4, on a second robot: the 7-joint
# Franka Emika Panda (data/robots/panda.urdf) instead of the paper's IRB140. Everything but
# the robot section, the scene file and the weighting is the IRB140 task's
# (data/tasks/estop_insertion.yaml), figure for figure: the same case, hole, grasp, states,
# gains and guards. With five task outputs (x, y, z, wx, wy) and seven joints the
# redundancy is 2: psi about the button axis and the Panda's elbow (self-motion).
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
name: estop_insertion_panda_fast
description: Insert a 22 mm emergency-stop button into a 22.3 mm hole with a Franka Emika Panda (Stolt et al. 2012, §4.3)

robot:
  urdf: ../robots/panda.urdf
  base_link: panda_link0
  tip_link: tool0                    # the flange (Franka's panda_link8); o2 is fixed to it
  # Elbow up, flange pointing down 0.15 m above its start height, joints 1, 3, 5, 7 at zero:
  # state 1 has a short, slow approach (as the IRB140's).
  initial_q_deg: [0, -15, 0, -145, 0, 130, 0]

scene: ../scenes/estop_panda.yaml    # the IRB140 scene with the Panda's servo limits

control:
  period: 0.004                      # 250 Hz, the rate of the paper's controller (and of ABB's external interface)
  solver: active_set                 # the real-time QP backend
  weighting:
    # Eq. (14) carried over: the arm (shoulder 1-2, upper arm 3, elbow 4) costs ten times the
    # wrist (joints 5-7), so the wrist rather than the arm takes up the motion.
    diagonal: [10, 10, 10, 10, 1, 1, 1]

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

outputs:                             # eq. (10)
  - {name: x, coordinate: x}
  - {name: y, coordinate: y}
  - {name: z, coordinate: z}
  - {name: wx, angular_velocity: x}  # angular velocity of Q about its local x axis (f2)
  - {name: wy, angular_velocity: y}
  # The rotation about the button axis (the redundant psi) is no task of its own; it is an
  # output only so that the contact states can bound its rate (see 'centre').
  - {name: wz, angular_velocity: z}

gains:
  # position [1/s]; force [m/(N s)]; torque [rad/(N m s)].
  # Position 2/s: a 0.1 m approach starts at 0.2 m/s and settles to 0.5 mm in 2.7 s.
  # Force 5e-4: with the 1e4 N/m sensor spring (scene: sensor.linear_stiffness) the force
  # loop closes at 5 rad/s, far below the 2/h = 500 rad/s stability bound of the sampled loop.
  # Torque 0.05: with the 100 N m/rad grasp and sensor spring (the softest link) the
  # torque loop also closes at 5 rad/s.
  x: {position: 6.840333081671599, force: 5.0e-4}
  y: {position: 6.840333081671599, force: 5.0e-4}
  z: {position: 6.840333081671599, force: 5.0e-4}
  wx: {position: 12.67077346273424, torque: 0.05}  # position: the eq. (8) gain about x_Q
  wy: {position: 12.67077346273424, torque: 0.05}

initial: go_to_start

states:
  - name: go_to_start
    description: (1) position control to a start pose above the nominal hole, tilted
    outputs:
      x: {mode: position, position: 0.0}     # over the nominal hole centre in x
      # 1.5 mm to +y: the tilted button's lowest rim point (8.9 mm to -y of the tip) lands
      # 7.4 mm from the centre, inside the window where the centring captures the hole.
      # Nearer the centre (under ~5 mm) the high side of the tilted end face may land on the
      # far (+y) rim where no lateral force pulls it in (4 of 22 such draws failed); up to
      # 10 mm, the farthest drawn, it is captured. The case error
      # (+-2 mm, +-2 deg about C's origin, 20 mm from the hole) moves the landing by up to
      # 2.7 mm in y. 500 draws (quatasc-bench compare --solvers active_set --weightings paper
      # --representations quaternion --seeds 500): start 3 mm 472 inserted, 2 mm 495,
      # 1.5 mm 497 (data/reference/monte_carlo/README.md).
      y: {mode: position, position: 0.0015}
      z: {mode: position, position: 0.015}   # tip 15 mm up: the lowest rim point (6.5 mm below the tip at 36 deg) clears the case by 8.5 mm
      wx: {mode: position}
      wy: {mode: position}
      wz: {mode: free}
    orientation: {euler: ZYZ, angles_deg: [-90, 36, 90]}  # the paper's start: 36 deg tilt about x_f1
    guards:
      - when:
          all:
            - reached: {output: x, tolerance: 0.0005}   # 0.5 mm: well inside the 5.9 mm margin above
            - reached: {output: y, tolerance: 0.0005}
            - reached: {output: z, tolerance: 0.0005}
            - orientation_reached: {tolerance_deg: 0.5}  # 0.5 deg of tilt moves the lowest rim point by 0.1 mm
        next: search
    timeout: 10.0                    # [s] 3.7x the 2.7 s a 0.1 m approach needs at 2/s

  - name: search
    description: (2) guarded search for contact along z (velocity control of y3)
    actions: [tare]                  # the tool hangs free at the start pose: zero the sensor here
    outputs:
      x: {mode: position, position: hold}
      y: {mode: position, position: hold}
      z: {mode: velocity, velocity: -0.05}   # 10 mm/s down: contact at k = 1e4 N/m grows 0.4 N per 4 ms sample, so 3 N is seen within 8 samples
      wx: {mode: position}
      wy: {mode: position}
      wz: {mode: free}
    orientation: hold
    guards:
      - when: {force: {component: norm, above: 3.0}}  # [N] |F|: the rim may first meet the hole edge, which pushes sideways; 15 sigma of the 0.2 N noise, below the 10 N press
        next: spiral
    timeout: 5.0                     # [s] 25 mm at 10 mm/s is 2.5 s; no contact by then means the case is not where it should be

  - name: spiral
    description: (2b) when the tilted rim rests on the top face beside the hole, spiral over the face while pressing lightly until it drops into the hole
    # Where the lowest rim point lands in the hole, contact is made at z ~ 2 mm (the body
    # meets the hole edge) and the guard fires in the next sample. Where the case is off
    # across the tilt (x) by more than ~3 mm, the rim lands on the top face instead, at
    # z ~ 5-6 mm, and the centring finds no lateral force to follow (docs/limitations.md):
    # the spiral moves the tool over the face until the rim drops in.
    outputs:
      x: {mode: position, position: hold}   # the spiral's centre: where contact was made
      y: {mode: position, position: hold}
      z: {mode: force, force: 5.0, gain: 2.0e-3}  # [N] light press; 4x the force gain, so that the rim drops at 10 mm/s once it has left the face (loop at 20 rad/s)
      wx: {mode: position}
      wy: {mode: position}
      wz: {mode: free, limit: 0.2}    # [rad/s]
    orientation: hold
    # 1.5 mm between turns, narrower than the ~4 mm window in which the rim drops in and is
    # centred (case errors of -4 and +3 mm in y and -4 mm in x insert without a search);
    # at 4 mm/s the 12 s timeout ends the search at a radius of 4.8 mm (pi r^2 / pitch of
    # path), 1.8 times the 2.7 mm the scene's case error moves the hole (data/reference/
    # monte_carlo/README.md); max_radius 6 mm is not reached. Measured: a case 5 mm off in x is found after
    # 10.5 s, 4 mm after 4.9 s.
    pattern: {spiral: {outputs: [x, y], pitch: 0.0015, max_radius: 0.006, speed: 0.004}}
    guards:
      # The rim below the height at which it rests on the face (5-6 mm): it is in the hole.
      # Other guards were tried and dropped: a lateral force above 3 or 6 N fires on the
      # face's friction and edge contacts; a press lost (F_z < 1 N) fires on stick-slip.
      - when: {output: {name: z, below: 0.0045}}
        next: centre
      # Added with the recovery: a rim caught on the hole's wall, the spiral dragging it (the
      # case off by twice the scene's range: 38.9 N on seed 7033, 30.3 N on 8119). The rim is
      # then partly in the hole: centre on it. Draws 7001-7040 at x2: peak 18.0 N instead of 38.9.
      - when: {force: {component: xy, above: 8}}   # [N] 3x the 5 N press: no friction of the face
        next: centre
    timeout: 12.0                    # [s] no drop within 4.8 mm of the contact: the case is not where the strategy can find it

  - name: centre
    description: (3) force control to the hole centre (F_x, F_y -> 0, F_z -> 10 N)
    outputs:
      x: {mode: force, force: 0.0, gain: 0.029999999999999995}  # [m/(N s)] the gains' force gain, written out for the tuner
      y: {mode: force, force: 0.0}
      z: {mode: force, force: 10.0}  # [N] the paper's pressing force
      wx: {mode: position}
      wy: {mode: position}
      # The spin of the part about its own axis (psi, the redundancy) is bounded while it is
      # in contact: 1/2 q'Mq' alone leaves psi free, and the inertia weighting M(q) then spins
      # the button in the hole with joint 6, the cheapest joint of M(q) (1.7 rad/s at the start
      # of 'reorient', a 10 N m jam). The paper and velocity weightings peak at 0.23-0.25 rad/s
      # in the nominal run (median 0.1). Tuned on seeds 1-40 with the inertia weighting: a
      # bound of 0.3 still let a button caught in the hole be twisted to the 10 N m limit
      # (1 of 40), 0.15 left one align timeout, 0.2 inserted all 40.
      wz: {mode: free, limit: 0.2}    # [rad/s]
    orientation: hold                # keep the tilt while centring
    guards:
      - when:
          any:
            - all:
                - force: {component: xy, below: 1.0}   # [N] lateral force 10 % of the press: centred
                - output: {name: z, below: -0.002}     # [m] tip 2 mm below the top face: the tilted button is in the hole
                - time_in_state: {at_least: 1.3748180334828717}       # [s] 2.5 force-loop time constants: not a transient
            - time_in_state: {at_least: 0.3}           # [s] 15 time constants: centred as well as it will be
        next: reorient
    timeout: 6.0                     # [s] never reached (the 3 s guard fires first); kept because every state has one

  - name: reorient
    description: (4) reorient to the assumed upright position while pressing
    outputs:
      x: {mode: force, force: 0.0}
      # [N] a lean: the case pushes back on the tool along +y, so the tool presses 2 N (a
      # fifth of the press) towards -y, the low side of the tilt (the tip's lowest rim point).
      # Where 'centre' ends with the tip a few mm off the hole's axis towards +y, the hole's
      # chord along x under the tip is narrower than the 22 mm button (draw 1007: 3.1 mm
      # off along +y, 0.6 mm in x, a 21.4 mm chord): the rim's ends across the tilt rest on the edge either
      # side, and straightening the button about its tip leaves it there, upright on the
      # face (an 'align' timeout). The lean draws it towards -y, over the centre: it drops in.
      # Seeds 2001-2500 (analytic hole model, paper weighting): 493 of 500 inserted with
      # 0 N, 500 with 1 N and with 2 N; seeds 2001-2200 with the inertia weighting: 199
      # with 1 N, 200 with 2 N (data/reference/lean_tuning_2001_2500). Other draws:
      # `docs/results.md#shipped-physics`.
      y: {mode: force, force: 8}
      z: {mode: force, force: 10.0}  # [N] keep pressing: the button slides down as it straightens
      wx: {mode: position, gain: 1.2430031879319146}  # [1/s] slow: the rim must slide along the hole edge, not be levered against it
      wy: {mode: position, gain: 1.2430031879319146}
      wz: {mode: free, limit: 0.5999999999999999}    # [rad/s]
    # Upright. In ZYZ this is theta = 0, the representation singularity; as a quaternion
    # it is the identity and perfectly regular (the point of the paper).
    orientation: {euler: ZYZ, angles_deg: [-90, 0, 90]}
    guards:
      - when: {orientation_reached: {tolerance_deg: 1.0}}  # 1 deg, the tilt the issue accepts after insertion
        next: align
    timeout: 15.0                    # [s] 36 deg at 0.5/s decays to 1 deg in 7.2 s free; contact friction slows it

  - name: align
    description: (5) torques about x and y -> 0, pushing the button fully down
    outputs:
      x: {mode: force, force: 0.0}
      y: {mode: force, force: 0.0}
      z: {mode: force, force: 15.0, gain: 0.0020000000000000005}  # [N]; the gains' force gain, written out for the tuner. The head on the case carries up to F r ~ 0.15 N m
      wx: {mode: torque, torque: 0.0, gain: 0.1}  # [rad/(N m s)] loop at 10 rad/s on the 100 N m/rad grasp
      wy: {mode: torque, torque: 0.0, gain: 0.1}
      wz: {mode: free, limit: 0.2}    # [rad/s]
    guards:
      # Success needs the button in and the head flat on the case: there is no time-only
      # way out of this state (a drifting sensor bias once let a time guard report success
      # with the button out of the hole).
      - when:
          all:
            - output: {name: z, below: -0.019}   # [m] within 1 mm of the 20 mm body length: the head is on the case
            - force: {component: z, above: 10.0} # [N] and pressing on it
            - torque: {component: xy, below: 0.02}  # [N m] flat: no moment left (torque noise 0.003)
            - time_in_state: {at_least: 0.5}     # [s]
        next: release
      # Not in after 1 s of pressing (the press descends at tens of mm/s, so a button over the
      # hole is 10 mm deep within 0.3 s): it stands on the face beside the hole. Try once more.
      - when:
          all:
            - time_in_state: {at_least: 1}          # [s]
            - output: {name: z, above: -0.010}        # [m] less than half the body in
        next: retry_tilt
    timeout: 8.0                     # [s] not inserted and flat by then: safe stop

  - name: retry_tilt
    description: (5b) the button stands on the face, tilt it again about its tip while pressing lightly; then centre and straighten once more
    # Measured with the IRB140 on draws 8101-8120 (data/tuning/estop_fast_robust.yaml), 4 N lean:
    # without this recovery 18/20 (paper), 15/20 (inertia) and 14/20 (paper, case error x2)
    # inserted, all failures 'align' timeouts with the button upright on the face; with it 20,
    # 20 and 19 (a spiral timeout). The second attempt ends in a safe stop if it fails too.
    outputs:
      x: {mode: force, force: 0.0}
      y: {mode: force, force: 0.0}
      z: {mode: force, force: 5.0}    # [N] light: the rim must be free to drop into the hole
      wx: {mode: position, gain: 3.0}  # [1/s] 20 deg in about 1 s
      wy: {mode: position, gain: 3.0}
      wz: {mode: free, limit: 0.2}    # [rad/s]
    orientation: {euler: ZYZ, angles_deg: [-90, -20, 90]}  # 20 deg about -x_f1: the rim goes down at +y, where the hole is
    guards:
      - when: {orientation_reached: {tolerance_deg: 1.0}}
        next: retry_centre
    timeout: 5.0                     # [s]

  - name: retry_centre
    description: (5c) as (3), force control to the hole centre (F_x, F_y -> 0, F_z -> 10 N)
    outputs:
      x: {mode: force, force: 0.0, gain: 0.029999999999999995}  # [m/(N s)] the gains' force gain, written out for the tuner
      y: {mode: force, force: 0.0}
      z: {mode: force, force: 10.0}  # [N] the paper's pressing force
      wx: {mode: position}
      wy: {mode: position}
      # The spin of the part about its own axis (psi, the redundancy) is bounded while it is
      # in contact: 1/2 q'Mq' alone leaves psi free, and the inertia weighting M(q) then spins
      # the button in the hole with joint 6, the cheapest joint of M(q) (1.7 rad/s at the start
      # of 'reorient', a 10 N m jam). The paper and velocity weightings peak at 0.23-0.25 rad/s
      # in the nominal run (median 0.1). Tuned on seeds 1-40 with the inertia weighting: a
      # bound of 0.3 still let a button caught in the hole be twisted to the 10 N m limit
      # (1 of 40), 0.15 left one align timeout, 0.2 inserted all 40.
      wz: {mode: free, limit: 0.2}    # [rad/s]
    orientation: hold                # keep the tilt while centring
    guards:
      - when:
          any:
            - all:
                - force: {component: xy, below: 1.0}   # [N] lateral force 10 % of the press: centred
                - output: {name: z, below: -0.002}     # [m] tip 2 mm below the top face: the tilted button is in the hole
                - time_in_state: {at_least: 1.3748180334828717}       # [s] 2.5 force-loop time constants: not a transient
            - time_in_state: {at_least: 0.3}           # [s] 15 time constants: centred as well as it will be
        next: retry_reorient
    timeout: 6.0                     # [s] never reached (the 3 s guard fires first); kept because every state has one

  - name: retry_reorient
    description: (5d) as (4), reorient to the assumed upright position while pressing
    outputs:
      x: {mode: force, force: 0.0}
      # [N] a lean: the case pushes back on the tool along +y, so the tool presses 2 N (a
      # fifth of the press) towards -y, the low side of the tilt (the tip's lowest rim point).
      # Where 'centre' ends with the tip a few mm off the hole's axis towards +y, the hole's
      # chord along x under the tip is narrower than the 22 mm button (draw 1007: 3.1 mm
      # off along +y, 0.6 mm in x, a 21.4 mm chord): the rim's ends across the tilt rest on the edge either
      # side, and straightening the button about its tip leaves it there, upright on the
      # face (an 'align' timeout). The lean draws it towards -y, over the centre: it drops in.
      # Seeds 2001-2500 (analytic hole model, paper weighting): 493 of 500 inserted with
      # 0 N, 500 with 1 N and with 2 N; seeds 2001-2200 with the inertia weighting: 199
      # with 1 N, 200 with 2 N (data/reference/lean_tuning_2001_2500). Other draws:
      # `docs/results.md#shipped-physics`.
      y: {mode: force, force: -5.2}  # [N] the lean of reorient, towards +y as the tilt
      z: {mode: force, force: 10.0}  # [N] keep pressing: the button slides down as it straightens
      wx: {mode: position, gain: 1.2430031879319146}  # [1/s] slow: the rim must slide along the hole edge, not be levered against it
      wy: {mode: position, gain: 1.2430031879319146}
      wz: {mode: free, limit: 0.5999999999999999}    # [rad/s]
    # Upright. In ZYZ this is theta = 0, the representation singularity; as a quaternion
    # it is the identity and perfectly regular (the point of the paper).
    orientation: {euler: ZYZ, angles_deg: [-90, 0, 90]}
    guards:
      - when: {orientation_reached: {tolerance_deg: 1.0}}  # 1 deg, the tilt the issue accepts after insertion
        next: retry_align
    timeout: 15.0                    # [s] 36 deg at 0.5/s decays to 1 deg in 7.2 s free; contact friction slows it

  - name: retry_align
    description: (5e) as (5) without a further retry, torques about x and y -> 0, pushing the button fully down
    outputs:
      x: {mode: force, force: 0.0}
      y: {mode: force, force: 0.0}
      z: {mode: force, force: 15.0, gain: 0.0020000000000000005}  # [N]; the gains' force gain, written out for the tuner. The head on the case carries up to F r ~ 0.15 N m
      wx: {mode: torque, torque: 0.0, gain: 0.1}  # [rad/(N m s)] loop at 10 rad/s on the 100 N m/rad grasp
      wy: {mode: torque, torque: 0.0, gain: 0.1}
      wz: {mode: free, limit: 0.2}    # [rad/s]
    guards:
      # Success needs the button in and the head flat on the case: there is no time-only
      # way out of this state (a drifting sensor bias once let a time guard report success
      # with the button out of the hole).
      - when:
          all:
            - output: {name: z, below: -0.019}   # [m] within 1 mm of the 20 mm body length: the head is on the case
            - force: {component: z, above: 10.0} # [N] and pressing on it
            - torque: {component: xy, below: 0.02}  # [N m] flat: no moment left (torque noise 0.003)
            - time_in_state: {at_least: 0.5}     # [s]
        next: release
    timeout: 8.0                     # [s] not inserted and flat by then: safe stop

  - name: release
    description: (6) release the button and move away in +z
    actions: [release]
    outputs:
      x: {mode: position, position: hold}
      y: {mode: position, position: hold}
      z: {mode: velocity, velocity: 0.10000000000000002}  # [m/s] 20 mm/s up
      wx: {mode: position}
      wy: {mode: position}
      wz: {mode: free}
    orientation: hold
    guards:
      - when:
          any:
            - output: {name: z, above: 0.03}     # [m] 50 mm above the inserted tip: clear of the button head
            - time_in_state: {at_least: 4.0}     # [s] 80 mm of travel at 20 mm/s
        next: done
    timeout: 6.0                     # [s] never reached (the 4 s guard fires first)

  - name: done
    terminal: success
