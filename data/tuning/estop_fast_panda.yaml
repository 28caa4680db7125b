# Tune the e-stop insertion by the Franka Emika Panda for speed (quatasc-bench tune, docs/tuning.md).
#
# The score is the cycle time's mean + 3 sigma over the inserted runs, with failures
# penalised; a point counts only if it inserts at least 99 % of the tuning runs (all 40),
# with a peak force of at most 30 N in every run, no QP unsolved and no joint limit
# exceeded. Every point runs on the same tuning draws; the tuned task is confirmed on 100
# other draws that the tune never saw. What the IRB140's two stages taught is in from the
# start (data/tuning/estop_fast_robust.yaml): the paper and inertia weightings both, the
# lean of 'reorient' and its spin bound, the spiral's guard height, and ranges wide enough
# that the optimum is not at an end of them.
version: 1
description: the Panda e-stop task, faster (the fast task's Panda counterpart)
task: ../tasks/estop_insertion_panda.yaml
runs:
  - {solver: active_set, weighting: paper, representation: quaternion, uncertainty_scale: 1.25}
  - {solver: active_set, weighting: inertia, representation: quaternion, uncertainty_scale: 1.25}

parameters:
  # State 1, go to start: the position gains [1/s] (settling to 0.5 mm takes ln(200)/K s)
  # and the orientation gains of eq. (8) [1/s] (36 deg to 0.5 deg takes ln(72)/K s), each
  # tied across its axes: the state ends when the slowest axis has arrived.
  - {keys: [gains.x.position, gains.y.position, gains.z.position], min: 1.0, max: 20.0, scale: log}
  - {keys: [gains.wx.position, gains.wy.position], min: 1.0, max: 20.0, scale: log}
  # State 2, search: the guarded descent [m/s].
  - {key: states.search.outputs.z.velocity, min: -0.05, max: -0.005}
  # Spiral: the tip height below which the rim is in the hole [m] (it rests on the face at 5-6 mm).
  - {key: states.spiral.guards.0.when.output.below, min: 0.002, max: 0.0048}
  # State 3, centre: how long the centring must hold, and its time-out guard [s].
  - {key: states.centre.guards.0.when.any.0.all.2.time_in_state.at_least, min: 0.1, max: 1.0}
  - {key: states.centre.guards.0.when.any.1.time_in_state.at_least, min: 0.3, max: 3.0}
  # State 4, reorient: the rate of straightening [1/s], both tilt axes.
  - {keys: [states.reorient.outputs.wx.gain, states.reorient.outputs.wy.gain], min: 0.2, max: 4.0, scale: log}
  # ... the lean towards the tilt's low side [N], and the bound of the spin about the button axis [rad/s].
  - {key: states.reorient.outputs.y.force, min: 0.0, max: 8.0}
  - {key: states.reorient.outputs.wz.limit, min: 0.05, max: 0.6, scale: log}
  # State 5, align: the press's force gain [m/(N s)]: with nothing below the button yet, the
  # descent is this gain x 15 N.
  - {key: states.align.outputs.z.gain, min: 2.0e-4, max: 8.0e-3, scale: log}
  # State 6, release: the retreat [m/s].
  - {key: states.release.outputs.z.velocity, min: 0.01, max: 0.2, scale: log}

objective: {sigma_weight: 3, failure_penalty_s: 30}
constraints:
  min_success_rate: 0.99
  wilson_lower_bound: false
  max_peak_force_N: 30
  no_qp_failure: true
  joint_limits_respected: true
seeds:
  tuning: {first: 8501, count: 20}
  confirmation: {first: 9601, count: 100}
optimizer: {method: subplex, max_evaluations: 100, global_evaluations: 0, initial_step: 0.3}
