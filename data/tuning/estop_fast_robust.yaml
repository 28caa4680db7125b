# Stage 2 of the fast task (quatasc-bench tune, docs/tuning.md): the stage-1 task, which
# data/tuning/estop_fast.yaml made from the paper's task, with a recovery added by hand
# (data/tasks/estop_insertion_fast_retry.yaml), tuned again on three sets of runs at once, so
# that no weighting and no case error pays for another's speed.
#
# Stage 1 tuned on the paper weighting alone. On 500 held-out draws it inserted 495 (paper),
# 294 (inertia) and, at twice the case error, 398 with 36 runs over 30 N: the tuner had
# bought speed where it did not look. Studied on draws 7001-7040 and 8101-8120 (never
# confirmation draws): the failures are 'align' timeouts with the button upright on the face
# beside the hole. The lean of 'reorient' (2 N), which draws the button over the hole at the
# paper's speed, is too weak at stage 1's: on 7001-7040 the inertia weighting inserted 24/40
# with 2 N, 39/40 with 4 N and 40/40 with 6 N; the spin about the button axis helps (a bound
# of 0.01 rad/s instead of 0.2: 11/40 paper). A stronger lean alone was not enough on
# 8101-8120 (4 N: 18/20 paper, 15/20 inertia, 14/20 paper at x2; 6 N: 18, 19, 16), and at
# twice the case error the spiral can drag the rim along the hole's wall (38.9 N, seed 7033).
# With the recovery and 4 N, 20, 20 and 19 of 20 (the 19th a spiral timeout at 30.3 N);
# with the spiral's lateral-force guard too, 19/20 at x2 with 18.9 N at most, and on
# 7001-7040 39/40 at x2 (18.0 N at most; 40/40 but 38.9 N without it) and 38/40 inertia at
# 1.25x. The first tune of this structure started there (commit 0ee46b0's files).
#
# On held-out draws 10001-10500 that tune inserted 500/500 under each weighting but 459/500 at
# twice the case error. Studied on draws 8201-8400 and 8401-8600 at x2 (never tuning nor
# confirmation draws): every recovery failed (17/17 on 8201-8400), because it tilted the rim
# towards -y again, where the button had slid past the hole; and the first attempts that
# failed had their rim 2-4 mm off the hole centre in x, which the centring's x force gain of
# 5e-4 m/(N s) does not take out within its 0.5 s. With the recovery towards +y and the
# centring's x gain at 1e-2, x2 went from 183/200 to 199/200 on 8201-8400 and from 181/200 to
# 198/200 on 8401-8600, and 1x stayed at 200/200 (paper and inertia). The tune starts from the
# first tune's values with those two changes in the task file, the x gain at 5e-4 and the
# recovery's lean mirrored (-6.4 N); it tunes the two new numbers as well, the x gain from
# 1e-2. A first such tune on 30 draws per set (8101-8130) found every point near the start
# inserting 90 of 90 runs, so it could not tell 99 % at x2 from 96 %: it shortened the
# centring's dwell to 0.3 s and x2 fell to 192/200 on 8201-8400. So the x2 set now runs on 80
# draws of its own (8121-8200), the x1.25 sets on 20; and the search's speed and the spiral's
# drop height, which no tune has moved, are left as they are.
# That tune (18 min 52 s, 101 evaluations) reached a median of 5.42 s at 1x on 8201-8400 but
# only 196/200 and 190/200 at x2 on 8201-8400 and 8401-8600: a success rate of 0.99 over 120
# pooled runs lets one of the 80 x2 runs fail, and it bought speed with a centring dwell of
# 0.36 s (at x2 every failure is the centring's: the rim not on the hole's centre line yet).
# So every tuning run must now insert (min_success_rate 1), and the dwell starts at 0.5 s.
version: 1
description: the fast task, robust across weightings and at twice the case error
task: ../tasks/estop_insertion_fast_retry.yaml
runs:
  - {solver: active_set, weighting: paper, representation: quaternion, uncertainty_scale: 1.25}
  - {solver: active_set, weighting: inertia, representation: quaternion, uncertainty_scale: 1.25}
  - {solver: active_set, weighting: paper, representation: quaternion, uncertainty_scale: 2.0,
     tuning_seeds: {first: 8121, count: 80}}

parameters:
  # go to start: position gains [1/s] and the orientation gains of eq. (8) [1/s]
  - {keys: [gains.x.position, gains.y.position, gains.z.position], min: 2.0, max: 20.0, scale: log}
  - {keys: [gains.wx.position, gains.wy.position], min: 2.0, max: 20.0, scale: log}
  # spiral: the lateral force at which the rim is caught on the hole's wall [N]
  - {key: states.spiral.guards.1.when.force.above, min: 8.0, max: 25.0}
  # centre (and its retry): how long the centring must hold, and its time-out guard [s]
  - {keys: [states.centre.guards.0.when.any.0.all.2.time_in_state.at_least,
            states.retry_centre.guards.0.when.any.0.all.2.time_in_state.at_least], min: 0.1, max: 1.5}
  - {keys: [states.centre.guards.0.when.any.1.time_in_state.at_least,
            states.retry_centre.guards.0.when.any.1.time_in_state.at_least], min: 0.5, max: 3.0}
  # ... and its x force gain [m/(N s)]: how fast a rim pressed on the curved wall moves to
  # the hole's centre line (on the 1e4 N/m series stiffness of sensor and grasp the loop at 250 Hz
  # stays stable below 2/(0.004 s * 1e4 N/m) = 0.05)
  - {keys: [states.centre.outputs.x.gain, states.retry_centre.outputs.x.gain], min: 5.0e-4, max: 3.0e-2, scale: log, start: 1.0e-2}
  # reorient (and its retry): the lean towards the tilt's low side [N] (the retry's low side
  # is +y), the straightening rate [1/s], the bound of the spin about the button axis [rad/s]
  - {key: states.reorient.outputs.y.force, min: 0.0, max: 8.0}
  - {key: states.retry_reorient.outputs.y.force, min: -8.0, max: 0.0}
  - {keys: [states.reorient.outputs.wx.gain, states.reorient.outputs.wy.gain,
            states.retry_reorient.outputs.wx.gain, states.retry_reorient.outputs.wy.gain], min: 0.3, max: 4.0, scale: log}
  - {keys: [states.reorient.outputs.wz.limit, states.retry_reorient.outputs.wz.limit], min: 0.05, max: 1.0, scale: log}
  # align (and its retry): the press's force gain [m/(N s)]; how long a press that has not
  # gone in waits before the retry [s]
  - {keys: [states.align.outputs.z.gain, states.retry_align.outputs.z.gain], min: 1.0e-3, max: 8.0e-3, scale: log}
  - {key: states.align.guards.1.when.all.0.time_in_state.at_least, min: 0.4, max: 3.0}
  # release: the retreat [m/s]
  - {key: states.release.outputs.z.velocity, min: 0.02, max: 0.3, scale: log}

objective: {sigma_weight: 3, failure_penalty_s: 30}
constraints:
  min_success_rate: 1.0
  wilson_lower_bound: false
  max_peak_force_N: 30
  no_qp_failure: true
  joint_limits_respected: true
seeds:
  tuning: {first: 8101, count: 20}
  confirmation: {first: 11001, count: 500}
optimizer: {method: subplex, max_evaluations: 100, global_evaluations: 0, initial_step: 0.2}
