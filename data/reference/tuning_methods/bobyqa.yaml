# The method comparison of docs/tuning.md#tuning-methods: a reduced stage 1 of the fast task
# (10 tuning draws instead of 30, narrower ranges, 60 evaluations), the same in all three
# files but for `optimizer.method` (bobyqa here). Run as
#   quatasc-bench tune --tuning data/reference/tuning_methods/bobyqa.yaml --out DIR --no-confirm
# Its report is in bobyqa/. The comments below are those of the stage-1 file it was cut from.
#
# Tune the paper's e-stop insertion for speed (quatasc-bench tune, docs/tuning.md).
#
# The score is the cycle time's mean + 3 sigma over the inserted runs, with failures
# penalised; a point counts only if it inserts at least 99 % of the tuning draws (all 30),
# with a peak force of at most 30 N in every run, no QP unsolved and no joint limit
# exceeded. Every point runs on the same tuning draws; the tuned task is confirmed on 500
# other draws that the tune never saw. The tuning draws are 1.25 times the scene's ranges:
# a first tune on 20 draws at the scene's ranges inserted all 20 but 482 of the 500
# confirmation draws (align timeouts), a point pushed to the edge of what those 20 allow;
# one on 40 draws at 1.5 times was still at a mean + 3 sigma of 11.2 s after 72 evaluations.
version: 1
description: the shipped e-stop task, faster (issue 28's fast task)
task: ../../tasks/estop_insertion.yaml
runs: {solver: active_set, weighting: paper, representation: quaternion, uncertainty_scale: 1.25}

parameters:
  # State 1, go to start: the position gains [1/s] (settling to 0.5 mm takes ln(200)/K s)
  # and the orientation gains of eq. (8) [1/s] (36 deg to 0.5 deg takes ln(72)/K s), each
  # tied across its axes: the state ends when the slowest axis has arrived.
  - {keys: [gains.x.position, gains.y.position, gains.z.position], min: 1.0, max: 10.0, scale: log}
  - {keys: [gains.wx.position, gains.wy.position], min: 1.0, max: 10.0, scale: log}
  # State 2, search: the guarded descent [m/s].
  - {key: states.search.outputs.z.velocity, min: -0.03, max: -0.005}
  # State 3, centre: how long the centring must hold, and its time-out guard [s].
  - {key: states.centre.guards.0.when.any.0.all.2.time_in_state.at_least, min: 0.1, max: 1.0}
  - {key: states.centre.guards.0.when.any.1.time_in_state.at_least, min: 0.5, max: 3.0}
  # State 4, reorient: the rate of straightening [1/s], both tilt axes.
  - {keys: [states.reorient.outputs.wx.gain, states.reorient.outputs.wy.gain], min: 0.2, max: 4.0, scale: log}
  # State 5, align: the press's force gain [m/(N s)]: with nothing below the button yet, the
  # descent is this gain x 15 N.
  - {key: states.align.outputs.z.gain, min: 2.0e-4, max: 4.0e-3, scale: log}
  # State 6, release: the retreat [m/s].
  - {key: states.release.outputs.z.velocity, min: 0.01, max: 0.1, scale: log}

objective: {sigma_weight: 3, failure_penalty_s: 30}
constraints:
  min_success_rate: 0.99
  wilson_lower_bound: false
  max_peak_force_N: 30
  no_qp_failure: true
  joint_limits_respected: true
seeds:
  tuning: {first: 8001, count: 10}
  confirmation: {first: 9001, count: 500}
optimizer: {method: bobyqa, max_evaluations: 60, global_evaluations: 0, initial_step: 0.4}
