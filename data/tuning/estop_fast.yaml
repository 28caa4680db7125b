# Tune the paper's e-stop insertion for speed (quatasc-bench tune, docs/tuning.md).
#
# The score is the cycle time's mean + 3 sigma over the inserted runs, with failures
# penalised; a point counts only if it inserts at least 99 % of the tuning draws, with a peak
# force of at most 30 N in every run, no QP unsolved and no joint limit exceeded. Every
# point is run on the same tuning draws; the result is confirmed on 500 other draws.
version: 1
description: the shipped e-stop task, faster (issue 28's fast task)
task: ../tasks/estop_insertion.yaml
runs: {solver: active_set, weighting: paper, representation: quaternion, uncertainty_scale: 1.0}

parameters:
  # State 1: the approach's position gain (settling to 0.5 mm takes ln(200)/K s).
  - {key: gains.x.position, min: 1.0, max: 8.0, scale: log}
  - {key: gains.y.position, min: 1.0, max: 8.0, scale: log}
  - {key: gains.z.position, min: 1.0, max: 8.0, scale: log}
  # State 2: the guarded descent [m/s].
  - {key: states.search.outputs.z.velocity, min: -0.03, max: -0.005}
  # State 3: how long the centring must hold, and its time-out guard [s].
  - {key: states.centre.guards.0.when.any.0.all.2.time_in_state.at_least, min: 0.1, max: 1.0}
  - {key: states.centre.guards.0.when.any.1.time_in_state.at_least, min: 0.5, max: 3.0}
  # State 4: the rate of straightening [1/s].
  - {key: states.reorient.outputs.wx.gain, min: 0.2, max: 3.0, scale: log}
  - {key: states.reorient.outputs.wy.gain, min: 0.2, max: 3.0, scale: log}
  # State 6: the retreat [m/s].
  - {key: states.release.outputs.z.velocity, min: 0.01, max: 0.1, scale: log}

objective: {sigma_weight: 3, failure_penalty_s: 30}
constraints:
  min_success_rate: 0.99
  wilson_lower_bound: false
  max_peak_force_N: 30
  no_qp_failure: true
  joint_limits_respected: true
seeds:
  tuning: {first: 8001, count: 40}
  confirmation: {first: 9001, count: 500}
optimizer: {method: subplex, max_evaluations: 120, global_evaluations: 0, initial_step: 0.15}
