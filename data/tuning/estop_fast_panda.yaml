# The fast task's Panda counterpart (quatasc-bench tune, docs/tuning.md): the Panda's task with
# the IRB140 fast task's stage-2 structure (data/tasks/estop_insertion_panda_retry.yaml),
# tuned from the IRB140's stage-2 values (each parameter's `start`) on both weightings at once.
#
# The score is the cycle time's mean + 3 sigma over the inserted runs, with failures
# penalised; a point counts only if it inserts at least 99 % of the tuning runs (all 30),
# with a peak force of at most 30 N in every run, no QP unsolved and no joint limit
# exceeded. Every point runs on the same tuning draws; the tuned task is confirmed on 100
# other draws that the tune never saw. Tuned from the Panda's own slow values instead (the
# IRB140's stage 1 took 151 evaluations from there), a tune here costs hours on 2 cores.
#
# A first tune from the IRB140's values (40 evaluations, 15 draws per set) stayed infeasible:
# peaks of 35.8 N on its tuning draws, 38.2 N on 9601-9700. Where they come from (draws
# 8601-8630, never tuning nor confirmation draws, at the first tune's best): every peak is at
# the start of `align`, up to 37.4 N with F = (11.3, 11.4, 33.8) N. The press descends at the
# IRB140's force gain x 15 N = 112 mm/s and hits the bottom harder than the Panda's servos
# can take up: with the gain at 2e-3 (30 mm/s) the largest peak on the same 30 draws was
# 15.7 N, all inserted, at a median of 7.73 s instead of 7.69 s. The tune starts there, with
# the IRB140's two later changes (the centring's x force gain, the recovery towards +y).
version: 1
description: the Panda e-stop task, faster (the fast task's Panda counterpart)
task: ../tasks/estop_insertion_panda_retry.yaml
runs:
  - {solver: active_set, weighting: paper, representation: quaternion, uncertainty_scale: 1.25}
  - {solver: active_set, weighting: inertia, representation: quaternion, uncertainty_scale: 1.25}

parameters:
  - {keys: [gains.x.position, gains.y.position, gains.z.position], min: 1.0, max: 20.0, scale: log, start: 5.463865498818545}
  - {keys: [gains.wx.position, gains.wy.position], min: 1.0, max: 20.0, scale: log, start: 15.408398395016189}
  - {key: states.search.outputs.z.velocity, min: -0.05, max: -0.005, start: -0.029827449993498657}
  - {key: states.spiral.guards.0.when.output.below, min: 0.002, max: 0.0045, start: 0.00375}
  - {key: states.spiral.guards.1.when.force.above, min: 8.0, max: 25.0, start: 11.175}
  - {keys: [states.centre.guards.0.when.any.0.all.2.time_in_state.at_least,
            states.retry_centre.guards.0.when.any.0.all.2.time_in_state.at_least], min: 0.1, max: 1.5, start: 1.0729430334828713}
  - {keys: [states.centre.guards.0.when.any.1.time_in_state.at_least,
            states.retry_centre.guards.0.when.any.1.time_in_state.at_least], min: 0.3, max: 3.0, start: 0.5}
  - {keys: [states.centre.outputs.x.gain, states.retry_centre.outputs.x.gain], min: 5.0e-4, max: 3.0e-2, scale: log, start: 1.0e-2}
  - {key: states.reorient.outputs.y.force, min: 0.0, max: 8.0, start: 6.4}
  - {key: states.retry_reorient.outputs.y.force, min: -8.0, max: 0.0, start: -6.4}
  - {keys: [states.reorient.outputs.wx.gain, states.reorient.outputs.wy.gain,
            states.retry_reorient.outputs.wx.gain, states.retry_reorient.outputs.wy.gain], min: 0.2, max: 4.0, scale: log, start: 1.2430031879319146}
  - {keys: [states.reorient.outputs.wz.limit, states.retry_reorient.outputs.wz.limit], min: 0.05, max: 0.8, scale: log, start: 0.6}
  - {keys: [states.align.outputs.z.gain, states.retry_align.outputs.z.gain], min: 2.0e-4, max: 8.0e-3, scale: log, start: 2.0e-3}
  - {key: states.align.guards.1.when.all.0.time_in_state.at_least, min: 0.4, max: 3.0, start: 1.0}
  - {key: states.release.outputs.z.velocity, min: 0.01, max: 0.2, scale: log, start: 0.1}

objective: {sigma_weight: 3, failure_penalty_s: 30}
constraints:
  min_success_rate: 0.99
  wilson_lower_bound: false
  max_peak_force_N: 30
  no_qp_failure: true
  joint_limits_respected: true
seeds:
  tuning: {first: 8501, count: 20}
  confirmation: {first: 9701, count: 100}   # 9601-9700 confirmed the first tune
optimizer: {method: subplex, max_evaluations: 60, global_evaluations: 0, initial_step: 0.15}
