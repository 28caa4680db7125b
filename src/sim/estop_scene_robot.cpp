// EstopScene in robot mode: the servo integrates the joint-velocity command every physics
// step and the flange follows forward kinematics of the interpolated q.

#include "estop_scene_impl.hpp"

#include <stdexcept>

namespace quatasc::sim {

EstopScene::EstopScene(const SceneConfig& config, const robot::RobotModel& model, const Eigen::VectorXd& q0,
                       const Uncertainty& uncertainty) {
  validate_scene(config);
  if (model.dof() == 0) throw std::invalid_argument("EstopScene: the robot model has no joints");
  if (config.servo.acceleration_limits.size() != 1 && config.servo.acceleration_limits.size() != model.dof())
    throw std::invalid_argument(
        (config.source_file.empty() ? std::string("<programmatic>") : config.source_file) +
        ": field 'servo.acceleration_limit_rad_s2': " + std::to_string(config.servo.acceleration_limits.size()) +
        " values for a robot with " + std::to_string(model.dof()) + " joints (give 1 or " +
        std::to_string(model.dof()) + ")");
  ServoModel servo(model, config.servo.acceleration_limits, config.servo.time_constant);
  servo.reset(q0);
  robot::RobotData data(model);
  robot::forward_kinematics_into(model, data, q0);
  impl_ = std::make_unique<Impl>(config, uncertainty, config.X_W_B * data.X_base_tip);
  impl_->robot.emplace(model);
  impl_->robot_data.emplace(*impl_->robot);
  impl_->servo.emplace(std::move(servo));
  impl_->settle_and_tare();
}

StepResult EstopScene::step(const Eigen::Ref<const Eigen::VectorXd>& qdot_command) {
  Impl& m = *impl_;
  StepResult r;
  if (!m.servo) {  // flange mode: hold the flange
    step_flange(m.X_W_F);
    r.sensor = &m.sensor.reading();
    r.q = &m.empty;
    r.qdot = &m.empty;
    r.physics_ok = m.physics_ok;
    return r;
  }
  r.command_status = m.servo->command(qdot_command);
  r.sensor = &m.control_period([&m](int) {
    m.servo->step(m.dt);
    robot::forward_kinematics_into(*m.robot, *m.robot_data, m.servo->q());
    return Eigen::Isometry3d(m.config.X_W_B * m.robot_data->X_base_tip);
  });
  r.q = &m.servo->q();
  r.qdot = &m.servo->qdot();
  r.physics_ok = m.physics_ok;
  return r;
}

}  // namespace quatasc::sim
