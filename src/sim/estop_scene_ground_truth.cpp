// EstopScene's ground truth: true poses, insertion depth and tilt, spring deflection, and
// the contact points of the last physics step with their forces.

#include "estop_scene_impl.hpp"

#include <algorithm>
#include <cmath>

namespace quatasc::sim {

using detail::to_eigen;

void EstopScene::Impl::fill_ground_truth(GroundTruth& g) const {
  g.time = time;
  g.X_W_C = X_W_C_true;
  g.X_W_H = X_W_H_true;
  g.X_W_F = X_W_F;
  g.released = released;
  g.X_G_T = X_G_T_true;

  const detail::Body& on_spring = carried();
  g.X_W_G = on_spring.reference_pose();
  g.X_S_G = X_W_S().inverse() * g.X_W_G;
  g.sensor_payload_mass = on_spring.mass_properties.mass;
  g.sensor_raw_S = last_raw_S;

  // The button: part of the tool while grasped, a body of its own after release.
  const btRigidBody& bb = released ? *button.body : *tool.body;
  g.X_W_T = released ? button.reference_pose() : g.X_W_G * X_G_T_true;
  const Eigen::Vector3d w = to_eigen(bb.getAngularVelocity());
  g.w_W_T = w;
  g.v_W_T = to_eigen(bb.getLinearVelocity()) + w.cross(g.X_W_T.translation() - to_eigen(bb.getCenterOfMassPosition()));

  g.X_H_T = X_W_H_true.inverse() * g.X_W_T;
  g.insertion_depth = -g.X_H_T.translation().z();
  g.lateral_offset = g.X_H_T.translation().head<2>();
  const double c = std::clamp(g.X_H_T.linear()(2, 2), -1.0, 1.0);  // z_T · z_H
  g.tilt = std::acos(c);
  fill_contacts(g);
}

namespace {

// The contact pair of a manifold and its "moving" side (the tool / empty gripper, else the
// free button); null for a pair the ground truth does not report.
const btCollisionObject* moving_side(const btPersistentManifold& man, const detail::Body& tool,
                                     const detail::Body& gripper, const detail::Body& button,
                                     const detail::Body& case_body, ContactPair& pair) {
  auto is = [](const btCollisionObject* o, const detail::Body& b) { return b.body && o == b.body.get(); };
  for (int side = 0; side < 2; ++side) {
    const btCollisionObject* a = side == 0 ? man.getBody0() : man.getBody1();
    const btCollisionObject* b = side == 0 ? man.getBody1() : man.getBody0();
    if (is(a, tool) && is(b, case_body))
      pair = ContactPair::kToolCase;
    else if (is(a, gripper) && is(b, case_body))
      pair = ContactPair::kGripperCase;
    else if (is(a, gripper) && is(b, button))
      pair = ContactPair::kGripperButton;
    else if (is(a, button) && is(b, case_body))
      pair = ContactPair::kButtonCase;
    else
      continue;
    return a;
  }
  return nullptr;
}

}  // namespace

void EstopScene::Impl::fill_contacts(GroundTruth& g) const {
  const detail::Body& on_spring = carried();
  // Contacts of the last step: impulses / dt are the step's mean forces.
  g.num_contacts = 0;
  g.contact_on_tool_W.setZero();
  const Eigen::Vector3d p_S = X_W_S().translation();
  const btRigidBody* sensor_body = on_spring.body.get();
  const int nm = dispatcher->getNumManifolds();
  for (int i = 0; i < nm; ++i) {
    const btPersistentManifold* man = dispatcher->getManifoldByIndexInternal(i);
    ContactPair pair = ContactPair::kToolCase;
    const btCollisionObject* mover = moving_side(*man, tool, gripper, button, case_body, pair);
    if (!mover) continue;
    const bool mover_is_0 = mover == man->getBody0();
    for (int j = 0; j < man->getNumContacts(); ++j) {
      const btManifoldPoint& pt = man->getContactPoint(j);
      if (pt.getAppliedImpulse() <= 0) continue;  // not pressing this step
      // Bullet pushes body 0 along +normalWorldOnB (and its friction along +lateral dirs).
      const double sgn = mover_is_0 ? 1.0 : -1.0;
      const Eigen::Vector3d n = sgn * to_eigen(pt.m_normalWorldOnB);
      const double fn = pt.getAppliedImpulse() / dt;
      const Eigen::Vector3d ft = sgn *
                                 (to_eigen(pt.m_lateralFrictionDir1) * pt.m_appliedImpulseLateral1 +
                                  to_eigen(pt.m_lateralFrictionDir2) * pt.m_appliedImpulseLateral2) /
                                 dt;
      const Eigen::Vector3d p = to_eigen(mover_is_0 ? pt.getPositionWorldOnA() : pt.getPositionWorldOnB());
      if (mover == sensor_body) {
        const Eigen::Vector3d f = fn * n + ft;
        g.contact_on_tool_W.head<3>() += f;
        g.contact_on_tool_W.tail<3>() += (p - p_S).cross(f);
      }
      if (g.num_contacts < GroundTruth::kMaxContacts) {
        ContactPoint& c = g.contacts[g.num_contacts++];
        c.pair = pair;
        const int child = mover_is_0 ? pt.m_index0 : pt.m_index1;
        c.on_button = (mover == tool.body.get() && child >= tool.first_button_child) || mover == button.body.get();
        c.p_W = p;
        c.n_W = n;
        c.normal_force = fn;
        c.friction_W = ft;
        c.distance = pt.getDistance();
      }
    }
  }
}

}  // namespace quatasc::sim
