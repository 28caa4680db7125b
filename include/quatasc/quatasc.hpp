#pragma once
/// \file
/// The whole public API of quatasc in one include:
///
/// \code
///   #include <quatasc/quatasc.hpp>
///   target_link_libraries(app PRIVATE quatasc::quatasc)
/// \endcode
///
/// One line per public header, layer by layer in the order of `docs/architecture.md#layers` (each layer needs
/// only those above it). Research code that links a single layer can include that layer's
/// headers instead (`quatasc::core` needs only Eigen). The headers of every layer are always
/// installed and none of them includes a third-party header other than Eigen (Bullet,
/// Ipopt, urdfdom and yaml-cpp stay inside the sources), so nothing here is conditional;
/// the link line decides which layers a program uses. tests/umbrella/ checks that every
/// public header is listed here (a backend's internal headers, such as active_set's
/// dual_engine.hpp, are not).

// the version (generated from CMake's project()) and the table behind every registry of names
#include <quatasc/registry.hpp>
#include <quatasc/version.hpp>

// geometry: conventions, quaternions, Euler sequences, twists and wrenches (quatasc::core)
#include <quatasc/geometry/conventions.hpp>
#include <quatasc/geometry/euler.hpp>
#include <quatasc/geometry/quaternion.hpp>
#include <quatasc/geometry/spatial.hpp>

// robot: serial model, FK, Jacobian, inertia (quatasc::core); URDF loading (quatasc::urdf)
#include <quatasc/robot/data_directory.hpp>
#include <quatasc/robot/robot_model.hpp>
#include <quatasc/robot/urdf.hpp>

// chain: feature chains, their kinematics, loop closure (quatasc::core)
#include <quatasc/chain/feature_chain.hpp>
#include <quatasc/chain/jacobian_structure.hpp>
#include <quatasc/chain/kinematics.hpp>
#include <quatasc/chain/loop_closure.hpp>

// task: outputs, constraint rows, controllers, orientation and Euler references (quatasc::core)
#include <quatasc/task/adaptive_force_gain.hpp>
#include <quatasc/task/euler_references.hpp>
#include <quatasc/task/orientation_control.hpp>
#include <quatasc/task/output_modes.hpp>
#include <quatasc/task/task.hpp>
#include <quatasc/task/task_data.hpp>
#include <quatasc/task/wrench_reading.hpp>

// qp: problem, solution, status, solver interface, .qp files (quatasc::core)
#include <quatasc/qp/hierarchy.hpp>
#include <quatasc/qp/hierarchy_solver.hpp>
#include <quatasc/qp/problem.hpp>
#include <quatasc/qp/qp_file.hpp>
#include <quatasc/qp/solver.hpp>
#include <quatasc/qp/solver_settings.hpp>

// solvers: the backends (quatasc::solver_<name>) and the registry (quatasc::solvers)
#include <quatasc/solvers/active_set/active_set_solver.hpp>
#include <quatasc/solvers/hierarchy/hierarchy_solver.hpp>
#include <quatasc/solvers/hierarchy/null_space_path.hpp>
#include <quatasc/solvers/ipopt/ipopt_solver.hpp>
#include <quatasc/solvers/pinv/pinv_solver.hpp>
#include <quatasc/solvers/registry/registry.hpp>

// controller: weighting, velocity QP, the per-sample pipeline (quatasc::core)
#include <quatasc/controller/controller.hpp>
#include <quatasc/controller/redundancy.hpp>
#include <quatasc/controller/redundancy_registry.hpp>
#include <quatasc/controller/velocity_qp.hpp>
#include <quatasc/controller/weighting.hpp>
#include <quatasc/controller/weighting_registry.hpp>

// sim: Bullet scene, servo, F/T sensor (quatasc::sim; the headers need no Bullet)
#include <quatasc/sim/diagnostics.hpp>
#include <quatasc/sim/estop_scene.hpp>
#include <quatasc/sim/ft_sensor.hpp>
#include <quatasc/sim/scene_config.hpp>
#include <quatasc/sim/servo.hpp>
#include <quatasc/sim/uncertainty.hpp>

// assembly: task files, state machine, the Assembly object, runner, logs, figures (quatasc::assembly)
#include <quatasc/assembly/adaptive_gains.hpp>
#include <quatasc/assembly/assembly.hpp>
#include <quatasc/assembly/extension.hpp>
#include <quatasc/assembly/fault_injection.hpp>
#include <quatasc/assembly/plant.hpp>
#include <quatasc/assembly/plots.hpp>
#include <quatasc/assembly/repetition_learning.hpp>
#include <quatasc/assembly/repetition_report.hpp>
#include <quatasc/assembly/replay_page.hpp>
#include <quatasc/assembly/run_log.hpp>
#include <quatasc/assembly/run_summary.hpp>
#include <quatasc/assembly/runner.hpp>
#include <quatasc/assembly/step_record.hpp>
#include <quatasc/assembly/search_pattern.hpp>
#include <quatasc/assembly/sensor_monitor.hpp>
#include <quatasc/assembly/state_machine.hpp>
#include <quatasc/assembly/task_compiler.hpp>
#include <quatasc/assembly/task_file.hpp>
#include <quatasc/assembly/task_spec.hpp>

// study: sweeps of solvers x redundancy resolutions x representations x seeds, their
// statistics and reports; the tuner (tuning files, the derivative-free search) (quatasc::study)
#include <quatasc/study/journal.hpp>
#include <quatasc/study/merge.hpp>
#include <quatasc/study/metrics.hpp>
#include <quatasc/study/names.hpp>
#include <quatasc/study/pair_replay.hpp>
#include <quatasc/study/paired.hpp>
#include <quatasc/study/record.hpp>
#include <quatasc/study/report.hpp>
#include <quatasc/study/results.hpp>
#include <quatasc/study/run.hpp>
#include <quatasc/study/statistics.hpp>
#include <quatasc/study/study.hpp>
#include <quatasc/study/sweep.hpp>
#include <quatasc/study/table.hpp>
#include <quatasc/study/task_values.hpp>
#include <quatasc/study/tune.hpp>
#include <quatasc/study/tune_assembly.hpp>
#include <quatasc/study/tuning_file.hpp>

// hardware: ABB EGM and ATI Net F/T (RDT) over UDP (quatasc::hardware; built with
// QUATASC_WITH_HARDWARE, which needs protobuf only inside the library)
#include <quatasc/hardware/egm_client.hpp>
#include <quatasc/hardware/egm_codec.hpp>
#include <quatasc/hardware/link_statistics.hpp>
#include <quatasc/hardware/link_watchdog.hpp>
#include <quatasc/hardware/netft_calibration.hpp>
#include <quatasc/hardware/netft_client.hpp>
#include <quatasc/hardware/rdt.hpp>
#include <quatasc/hardware/udp.hpp>

// robot_link: the assembly over EGM + RDT and the loopback robot (quatasc_robot_link, on
// assembly and hardware; built with both, not yet a package component)
#include <quatasc/robot_link/egm_plant.hpp>
#include <quatasc/robot_link/sim_robot.hpp>
