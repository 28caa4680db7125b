#pragma once
// The Bullet scene as the runner's plant: next_sample() returns at once, command() advances
// one control period (servo, physics sub-steps, sensor), exactly as run_assembly always ran.

#include <quatasc/assembly/plant.hpp>
#include <quatasc/robot/robot_model.hpp>
#include <quatasc/sim/estop_scene.hpp>

namespace quatasc::assembly {

class SimPlant final : public Plant {
 public:
  SimPlant(const sim::SceneConfig& config, const robot::RobotModel& model, const Eigen::VectorXd& q0,
           const sim::Uncertainty& uncertainty)
      : scene_(config, model, q0, uncertainty) {}

  int dof() const override { return static_cast<int>(scene_.q().size()); }
  double period() const override { return scene_.control_period(); }
  PlantStatus next_sample() override { return PlantStatus::kSample; }
  double time() const override { return scene_.time(); }
  const Eigen::VectorXd& q() const override { return scene_.q(); }
  const task::WrenchReading& sensor() const override { return scene_.sensor(); }
  void command(const Eigen::VectorXd& qdot) override { scene_.step(qdot); }
  const Eigen::VectorXd& metric_qdot() const override { return scene_.qdot(); }
  void tare_sensor() override { scene_.tare_sensor(); }
  void release() override { scene_.release(); }
  const sim::EstopScene* scene() const override { return &scene_; }

 private:
  sim::EstopScene scene_;
};

}  // namespace quatasc::assembly
