# Stage 3 of the fast task (quatasc-bench tune, docs/tuning.md#the-fast-task): the stage-2
# task (data/tasks/estop_insertion_fast_stage2.yaml, which data/tuning/estop_fast_robust.yaml made)
# tuned again in the three numbers stage 2 left where they started: the straightening rate of
# 'reorient' (the longest state, 2.81 s of the nominal 5.84 s: 36 deg decay to the 1 deg guard
# at 1.25/s) with the lean that draws the tilted button over the hole, and the retreat of
# 'release'. Subplex spent stage 2's 100 evaluations on the 14 parameters before these in its
# list (the rate moved by 1 %, the retreat not at all). The same three sets of runs and the
# same rule that every tuning run must insert; a confirmation range never used before.
version: 1
description: the fast task's straightening and retreat, robust across weightings and at twice the case error
task: ../tasks/estop_insertion_fast_stage2.yaml
runs:
  - {solver: active_set, weighting: paper, representation: quaternion, uncertainty_scale: 1.25}
  - {solver: active_set, weighting: inertia, representation: quaternion, uncertainty_scale: 1.25}
  - {solver: active_set, weighting: paper, representation: quaternion, uncertainty_scale: 2.0,
     tuning_seeds: {first: 8121, count: 80}}

parameters:
  # reorient (and its retry): the straightening rate [1/s] and the lean towards the tilt's low side [N]
  - {keys: [states.reorient.outputs.wx.gain, states.reorient.outputs.wy.gain,
            states.retry_reorient.outputs.wx.gain, states.retry_reorient.outputs.wy.gain], min: 0.3, max: 4.0, scale: log}
  - {key: states.reorient.outputs.y.force, min: 0.0, max: 8.0}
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
  confirmation: {first: 12001, count: 500}
optimizer: {method: subplex, max_evaluations: 40, global_evaluations: 0, initial_step: 0.2}
