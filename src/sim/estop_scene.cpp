// EstopScene: world construction, the physics step and sensor read-out, release, and
// flange-mode stepping. Robot mode is in estop_scene_robot.cpp, ground truth in
// estop_scene_ground_truth.cpp, the Bullet bodies in estop_scene_bodies.cpp.

#include "estop_scene_impl.hpp"
#include "compound_pairs.hpp"
#include "hole_contact.hpp"
#include "inlined_pass_solver.hpp"
#include "separated_pairs.hpp"

#include <algorithm>
#include <cmath>

namespace quatasc::sim {

using detail::to_bt;
using detail::to_eigen;

std::string physics_engine() {
  const int v = btGetVersion();
  return "Bullet " + std::to_string(v / 100) + "." + std::to_string(v % 100) + ", " +
         (btIsDoublePrecision() ? "double" : "single") + " precision, sequential impulse";
}

namespace {

// The sensor of one draw: the scene's bias plus the draw's.
SensorConfig drawn_sensor(const SceneConfig& cfg, const Uncertainty& u) {
  SensorConfig s = cfg.sensor;
  s.bias += u.sensor_bias;
  return s;
}

}  // namespace

EstopScene::Impl::Impl(const SceneConfig& cfg, const Uncertainty& u, const Eigen::Isometry3d& X_W_F0)
    : config(cfg),
      uncertainty(u),
      X_W_C_true(true_case_pose(cfg, u)),
      X_G_T_true(true_grasp(cfg, u)),
      dt(cfg.simulation.physics_step()),
      h(cfg.simulation.control_period),
      substeps(cfg.simulation.substeps),
      sensor(drawn_sensor(cfg, u), cfg.simulation.control_period, cfg.simulation.gravity,
             tool_mass_properties(cfg, true), u.noise_seed),
      X_W_F(X_W_F0) {
  detail::install_physics_allocation_hook();
  X_W_H_true = X_W_C_true;
  X_W_H_true.translation() +=
      X_W_C_true.linear() * Eigen::Vector3d(cfg.casing.hole_center.x(), cfg.casing.hole_center.y(), 0);

  // The pool of collision algorithms must hold ours (else Bullet writes past an element).
  btDefaultCollisionConstructionInfo pool;
  pool.m_customCollisionAlgorithmMaxElementSize = std::max(detail::SeparatedPairAlgorithms::max_algorithm_size(),
                                                           detail::CompoundPairAlgorithms::max_algorithm_size());
  if (cfg.casing.hole_model == HoleModel::kAnalytic) {
    hole_algorithms = std::make_unique<detail::HoleContactAlgorithms>();
    pool.m_customCollisionAlgorithmMaxElementSize =
        std::max(pool.m_customCollisionAlgorithmMaxElementSize, detail::HoleContactAlgorithms::max_algorithm_size());
  }
  collision_config = std::make_unique<btDefaultCollisionConfiguration>(pool);
  separated_pairs = std::make_unique<detail::SeparatedPairAlgorithms>(*collision_config);
  dispatcher = std::make_unique<btCollisionDispatcher>(collision_config.get());
  if (hole_algorithms) hole_algorithms->register_with(*dispatcher);
  separated_pairs->register_with(*dispatcher);
  compound_pairs = std::make_unique<detail::CompoundPairAlgorithms>(*collision_config);
  compound_pairs->register_with(*dispatcher);
  broadphase = std::make_unique<btDbvtBroadphase>();
  auto inlined = std::make_unique<detail::InlinedPassSolver>();  // Bullet's solver, its pass inlined
  inlined->set_extrapolation_every(cfg.simulation.solver_extrapolation_every);
  solver = std::move(inlined);
  world = std::make_unique<btDiscreteDynamicsWorld>(dispatcher.get(), broadphase.get(), solver.get(),
                                                    collision_config.get());
  world->setGravity(btVector3(0, 0, -cfg.simulation.gravity));
  btContactSolverInfo& info = world->getSolverInfo();
  info.m_numIterations = cfg.simulation.solver_iterations;
  // Bullet stops a step's iterations (and its split-impulse ones) once the largest squared
  // velocity change of one row in a pass is at most this (its btMax, not a sum): the
  // default 0 waits for an exactly repeated pass or the iteration count.
  info.m_leastSquaresResidualThreshold =
      cfg.simulation.solver_converged_velocity * cfg.simulation.solver_converged_velocity;
  info.m_erp = cfg.simulation.contact_erp;
  info.m_erp2 = cfg.simulation.contact_erp;
  // Penetration recovery (scene_config.hpp, PenetrationRecovery). Bullet splits only
  // penetrations deeper than the threshold; 0 takes every penetrating contact, and the
  // split pass runs at m_erp2 (its turn rate at Bullet's m_splitImpulseTurnErp).
  info.m_splitImpulse = cfg.simulation.penetration_recovery == PenetrationRecovery::kSplitImpulse;
  info.m_splitImpulsePenetrationThreshold = 0;
  // Two friction directions (a cone, not a single tangent); no randomized order, so
  // runs are deterministic.
  info.m_solverMode = SOLVER_USE_WARMSTARTING | SOLVER_USE_2_FRICTION_DIRECTIONS | SOLVER_SIMD;

  detail::build_case(cfg, X_W_C_true, case_body);
  world->addRigidBody(case_body.body.get(), detail::kGroupCase,
                      detail::kGroupTool | detail::kGroupGripper | detail::kGroupButton);

  flange_motion = std::make_unique<btDefaultMotionState>(to_bt(X_W_F0));
  detail::build_flange(flange, flange_motion.get());
  world->addRigidBody(flange.body.get(), detail::kGroupFlange, 0);

  const Eigen::Isometry3d X_W_G0 = X_W_F0 * cfg.sensor.X_F_S;  // undeflected
  detail::build_tool(cfg, X_G_T_true, tool);
  tool.set_reference_pose(X_W_G0);
  world->addRigidBody(tool.body.get(), detail::kGroupTool, detail::kGroupCase);
  tool_spring = detail::make_sensor_spring(cfg, *flange.body, tool, true, &tool_feedback);
  world->addConstraint(tool_spring.get(), true);

  // Built now, added at release(): no allocation of bodies in the loop.
  detail::build_gripper(cfg, gripper);
  gripper.set_reference_pose(X_W_G0);
  gripper_spring = detail::make_sensor_spring(cfg, *flange.body, gripper, false, &gripper_feedback);
  detail::build_button(cfg, button);
  button.set_reference_pose(X_W_G0 * X_G_T_true);
}

EstopScene::Impl::~Impl() {
  // Bullet's world touches its bodies' broadphase handles when it goes: take everything
  // out first, then the world, then the bodies (members, destroyed after this body).
  if (world) {
    world->removeConstraint(tool_spring.get());
    world->removeConstraint(gripper_spring.get());
    for (detail::Body* b : {&case_body, &flange, &tool, &gripper, &button})
      if (b->body && b->body->isInWorld()) world->removeRigidBody(b->body.get());
  }
  tool_spring.reset();
  gripper_spring.reset();
  world.reset();
}

void EstopScene::Impl::physics_step(const Eigen::Isometry3d& X_W_F_new) {
  X_W_F = X_W_F_new;
  flange_motion->setWorldTransform(to_bt(X_W_F_new));  // read by saveKinematicState
  const btRigidBody& carried_body = *carried().body;
  // btJointFeedback's moments are about the body's centre of mass where the rows were
  // built, i.e. at the start of the step.
  const Eigen::Vector3d p_W_com = to_eigen(carried_body.getCenterOfMassPosition());
  world->stepSimulation(dt, 0, dt);  // maxSubSteps = 0: exactly one step of dt
  time += dt;

  const btJointFeedback& fb = feedback();
  const Eigen::Vector3d f_W = to_eigen(fb.m_appliedForceBodyB);  // flange on tool, through the spring
  const Eigen::Vector3d tau_com_W = to_eigen(fb.m_appliedTorqueBodyB);
  const Eigen::Isometry3d X_W_Sn = X_W_S();
  const Eigen::Vector3d tau_S_W = tau_com_W + (p_W_com - X_W_Sn.translation()).cross(f_W);
  const Eigen::Matrix3d R_SW = X_W_Sn.linear().transpose();
  Vector6d raw;
  raw << -(R_SW * f_W), -(R_SW * tau_S_W);  // the tool on the sensor
  const Eigen::Vector3d p_now = to_eigen(carried_body.getCenterOfMassPosition());
  if (!raw.allFinite() || !p_now.allFinite() || (p_now - X_W_Sn.translation()).norm() > 1.0) physics_ok = false;
  last_raw_S = raw;
  sensor.accumulate(raw);
}

void EstopScene::Impl::settle_and_tare() {
  const Eigen::Isometry3d hold = X_W_F;
  const int periods = static_cast<int>(std::ceil(config.simulation.settle_time / h - 1e-9));
  for (int k = 0; k < periods; ++k) {
    sensor.begin_period();
    for (int s = 0; s < substeps; ++s) physics_step(hold);
    sensor.end_period(X_W_S().linear(), time);
    // While settling the filter tracks the raw value directly, so the tare is not the
    // low-pass's step response to the sudden weight.
    sensor.reset_filter(sensor.period_raw());
  }
  if (periods == 0) {  // one period is needed to have a value to tare at
    sensor.begin_period();
    for (int s = 0; s < substeps; ++s) physics_step(hold);
    sensor.end_period(X_W_S().linear(), time);
  }
  sensor.tare(X_W_S().linear());
  sensor.end_period(X_W_S().linear(), 0.0);  // a reading of the tared state at t = 0
  time = 0.0;
}

void EstopScene::Impl::release() {
  if (released) return;
  const btRigidBody& tb = *tool.body;
  const Eigen::Isometry3d X_W_G = tool.reference_pose();
  const Eigen::Vector3d v_com = to_eigen(tb.getLinearVelocity()), w = to_eigen(tb.getAngularVelocity());
  const Eigen::Vector3d p_com = to_eigen(tb.getCenterOfMassPosition());
  world->removeConstraint(tool_spring.get());
  world->removeRigidBody(tool.body.get());

  // The gripper and the button continue the tool's rigid motion, from where it was.
  auto continue_motion = [&](detail::Body& b, const Eigen::Isometry3d& X_W_ref) {
    b.set_reference_pose(X_W_ref);
    const Eigen::Vector3d p = to_eigen(b.body->getCenterOfMassPosition());
    b.body->setLinearVelocity(to_bt(Eigen::Vector3d(v_com + w.cross(p - p_com))));
    b.body->setAngularVelocity(to_bt(w));
    b.body->setInterpolationLinearVelocity(b.body->getLinearVelocity());
    b.body->setInterpolationAngularVelocity(b.body->getAngularVelocity());
  };
  continue_motion(gripper, X_W_G);
  continue_motion(button, X_W_G * X_G_T_true);
  world->addRigidBody(gripper.body.get(), detail::kGroupGripper, detail::kGroupCase | detail::kGroupButton);
  world->addRigidBody(button.body.get(), detail::kGroupButton, detail::kGroupCase | detail::kGroupGripper);
  world->addConstraint(gripper_spring.get(), true);
  // A robot controller switches its load data when the gripper opens; so does the model.
  sensor.set_payload(tool_mass_properties(config, false));
  released = true;
}

// ---------------------------------------------------------------------------------------

EstopScene::EstopScene(const SceneConfig& config, const Eigen::Isometry3d& X_W_F0, const Uncertainty& uncertainty) {
  validate_scene(config);
  if (!X_W_F0.matrix().allFinite()) throw std::invalid_argument("EstopScene: the initial flange pose is not finite");
  impl_ = std::make_unique<Impl>(config, uncertainty, X_W_F0);
  impl_->settle_and_tare();
}

EstopScene::~EstopScene() = default;
EstopScene::EstopScene(EstopScene&&) noexcept = default;
EstopScene& EstopScene::operator=(EstopScene&&) noexcept = default;

const task::WrenchReading& EstopScene::step_flange(const Eigen::Isometry3d& X_W_F_end) {
  Impl& m = *impl_;
  if (m.servo) {  // robot mode: the robot holds its last command
    step(m.servo->command());
    return m.sensor.reading();
  }
  if (!X_W_F_end.matrix().allFinite()) return step_flange(m.X_W_F);  // non-finite: hold
  const Eigen::Isometry3d X0 = m.X_W_F;
  const Eigen::Quaterniond q0(X0.linear()), q1(X_W_F_end.linear());
  const Eigen::Vector3d p0 = X0.translation(), p1 = X_W_F_end.translation();
  return m.control_period([&](int s) {
    const double f = static_cast<double>(s) / m.substeps;
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = q0.slerp(f, q1).toRotationMatrix();
    X.translation() = (1.0 - f) * p0 + f * p1;
    return X;
  });
}

void EstopScene::release() { impl_->release(); }
bool EstopScene::released() const { return impl_->released; }
void EstopScene::tare_sensor() { impl_->sensor.tare(impl_->X_W_S().linear()); }

const Eigen::Isometry3d& EstopScene::nominal_case_pose() const { return impl_->config.casing.X_W_C_nominal; }
Eigen::Isometry3d EstopScene::nominal_hole_pose() const { return sim::nominal_hole_pose(impl_->config); }
const Eigen::Isometry3d& EstopScene::nominal_grasp() const { return impl_->config.gripper.X_G_T_nominal; }
const Eigen::Isometry3d& EstopScene::sensor_in_flange() const { return impl_->config.sensor.X_F_S; }
const Eigen::Isometry3d& EstopScene::flange_pose() const { return impl_->X_W_F; }
const task::WrenchReading& EstopScene::sensor() const { return impl_->sensor.reading(); }
const Eigen::VectorXd& EstopScene::q() const { return impl_->servo ? impl_->servo->q() : impl_->empty; }
const Eigen::VectorXd& EstopScene::qdot() const { return impl_->servo ? impl_->servo->qdot() : impl_->empty; }
const ServoModel* EstopScene::servo() const { return impl_->servo ? &*impl_->servo : nullptr; }
double EstopScene::time() const { return impl_->time; }
double EstopScene::control_period() const { return impl_->h; }
double EstopScene::physics_step() const { return impl_->dt; }
const SceneConfig& EstopScene::config() const { return impl_->config; }
const Uncertainty& EstopScene::uncertainty() const { return impl_->uncertainty; }

GroundTruth EstopScene::ground_truth() const {
  GroundTruth g;
  impl_->fill_ground_truth(g);
  return g;
}
void EstopScene::ground_truth(GroundTruth& out) const { impl_->fill_ground_truth(out); }

}  // namespace quatasc::sim
