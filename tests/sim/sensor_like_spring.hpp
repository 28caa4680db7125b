#pragma once
// The scenes' sensor in small, for the solver tests' worlds (InlinedPassSolver.*,
// ExtrapolatedPasses.*): a kinematic flange that touches nothing, and a six-axis spring from it
// to the block it holds, every axis free and sprung as the scenes' sensor is.

#include <BulletDynamics/ConstraintSolver/btGeneric6DofSpring2Constraint.h>
#include <btBulletDynamicsCommon.h>

namespace quatasc::sim::detail {

struct KinematicFlange {
  btSphereShape shape{0.005};
  btDefaultMotionState motion;
  btRigidBody body{btRigidBody::btRigidBodyConstructionInfo(0.0, &motion, &shape)};

  KinematicFlange() {
    body.setCollisionFlags(body.getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
    body.setActivationState(DISABLE_DEACTIVATION);
  }
  /// Where it starts (its interpolation pose too: else its first step moves it from the origin).
  void start_at(const btTransform& X) {
    body.setWorldTransform(X);
    motion.setWorldTransform(X);
    body.setInterpolationWorldTransform(X);
  }
  /// Where the next step takes it.
  void move_to(const btTransform& X) { motion.setWorldTransform(X); }
};

inline void make_sensor_like(btGeneric6DofSpring2Constraint& spring) {
  for (int i = 0; i < 6; ++i) {
    spring.setLimit(i, 1.0, -1.0);  // free axis: only the spring acts, as the scenes' sensor
    spring.enableSpring(i, true);
    spring.setStiffness(i, i < 3 ? 1e4 : 5.0, false);   // ωdt ≤ 0.25, as the scenes' rule
    spring.setDamping(i, i < 3 ? 60.0 : 0.015, false);  // damping ratio ~0.5
    spring.setEquilibriumPoint(i, 0.0);
  }
}

}  // namespace quatasc::sim::detail
