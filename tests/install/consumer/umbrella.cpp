// The documented API through the one header: loads the e-stop task installed with quatasc,
// compiles it, and runs one controller sample against the scene's frames; one call per
// layer. Exits non-zero on a mismatch.
//
//   consumer_umbrella <prefix>/share/quatasc/tasks/estop_insertion.yaml

#include <quatasc/quatasc.hpp>

#include <cstdio>
#include <exception>

int main(int argc, char** argv) {
  using namespace quatasc;
  if (argc != 2) {
    std::fprintf(stderr, "usage: consumer_umbrella <estop_insertion.yaml>\n");
    return 2;
  }
  try {
    const assembly::TaskSpec spec = assembly::load_task_file(argv[1]);
    const robot::RobotModel model = robot::load_urdf(spec.robot.urdf, spec.robot.base_link, spec.robot.tip_link);
    const sim::SceneConfig scene_config = sim::load_scene(spec.scene);
    sim::EstopScene scene(scene_config, model, spec.robot.initial_q, sim::no_uncertainty(1));
    task::Task task =
        assembly::compile_task(spec, assembly::compile_chain(spec, assembly::parse_representation("quaternion")),
                               model.dof(), scene_config.X_W_B, scene.sensor_in_flange());
    controller::Controller ctrl(model, std::move(task),
                                controller::WeightingMatrix(model, controller::Weighting::kPaper),
                                [] { return solvers::make("active_set"); });
    for (int i = 0; i < ctrl.task().num_outputs(); ++i)
      task::set_mode(ctrl.task(), ctrl.task_data(), i, task::ControlMode::kPosition);
    const controller::ControlStep& step = ctrl.update(spec.robot.initial_q, Vector6d::Zero());
    const Eigen::Quaterniond Q =
        geometry::euler_to_quaternion(geometry::EulerSequence::ZYZ, Eigen::Vector3d(0.1, 0.2, 0.3));
    std::printf("%s: %d joints, %d outputs, %zu solvers, QP %s, |Q| = %.12f\n", model.name.c_str(), model.dof(),
                ctrl.task().num_outputs(), solvers::backend_names().size(), qp::to_string(step.qp_status), Q.norm());
    if (step.qp_status != qp::Status::kSolved || step.fallback || !step.qdot.allFinite()) {
      std::fprintf(stderr, "consumer_umbrella: the controller sample was not solved\n");
      return 1;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "consumer_umbrella: %s\n", e.what());
    return 1;
  }
  return 0;
}
