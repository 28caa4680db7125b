/// \file
/// Forward kinematics and the chain Jacobian J_f (see quatasc/chain/kinematics.hpp).

#include <quatasc/chain/kinematics.hpp>

#include <quatasc/geometry/quaternion.hpp>

#include <algorithm>
#include <stdexcept>

namespace quatasc::chain {

ChainData::ChainData(const FeatureChain& chain)
    : chi(chain.initial_coordinates()),
      X_W_frame(static_cast<std::size_t>(chain.num_frames()), Eigen::Isometry3d::Identity()),
      J_f(Matrix6Xd::Zero(6, chain.num_velocities())),
      layout(jacobian_layout(chain)),
      J_sel(Matrix6Xd::Zero(6, chain.num_velocities())),
      normal_matrix(Eigen::MatrixXd::Zero(chain.num_velocities(), chain.num_velocities())),
      rhs(Eigen::VectorXd::Zero(chain.num_velocities())),
      step(Eigen::VectorXd::Zero(chain.num_velocities())),
      ldlt(chain.num_velocities()),
      chi_backup(chi) {
  // An LDLT constructed with a size leaves its status uninitialised until compute(); copying
  // such a ChainData (a warm start, a backup) then reads an indeterminate enum (UBSan).
  // Factorising the identity once gives it a defined state, sized, so later computes do not
  // allocate.
  ldlt.compute(Eigen::MatrixXd::Identity(chain.num_velocities(), chain.num_velocities()));
  translation_scalars_only = std::all_of(chain.primitives().begin(), chain.primitives().end(), [](const Primitive& p) {
    return p.scalar_index < 0 || p.type == ElementKind::kTranslation;
  });
  update_kinematics_and_jacobian(chain, *this);
}

namespace {

// Pose of frame i + 1 in frame i for primitive p at the coordinates chi.
Eigen::Isometry3d local_transform(const Primitive& p, const FeatureCoordinates& chi) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  switch (p.type) {
    case ElementKind::kFixed: return p.X_fixed;
    case ElementKind::kTranslation: {
      const double s = p.scalar_index >= 0 ? chi.scalars[p.scalar_index] : p.value;
      X.translation() = s * p.axis;
      return X;
    }
    case ElementKind::kRotation: {
      const double theta = p.scalar_index >= 0 ? chi.scalars[p.scalar_index] : p.value;
      X.linear() = Eigen::AngleAxisd(theta, p.axis).toRotationMatrix();
      return X;
    }
    case ElementKind::kQuaternion:
      X.linear() = (p.role == Role::kFeature ? chi.Q : p.Q_value).toRotationMatrix();
      return X;
    case ElementKind::kEuler: break;  // never in a compiled chain (ElementKind)
  }
  return X;
}

}  // namespace

void update_kinematics(const FeatureChain& chain, ChainData& data) {
  data.X_W_frame[0] = chain.X_W_o1();
  update_frames_from(chain, data, 0);
  update_named_frames(chain, data);
}

void update_kinematics_from(const FeatureChain& chain, ChainData& data, int first) {
  update_frames_from(chain, data, first);
  update_named_frames(chain, data);
}

void update_frames_from(const FeatureChain& chain, ChainData& data, int first) {
  const std::vector<Primitive>& prims = chain.primitives();
  for (std::size_t i = static_cast<std::size_t>(std::max(first, 0)); i < prims.size(); ++i) {
    const Primitive& p = prims[i];
    const Eigen::Isometry3d& X_i = data.X_W_frame[i];
    Eigen::Isometry3d& X_next = data.X_W_frame[i + 1];
    switch (p.type) {
      case ElementKind::kTranslation: {
        // X_i · (I, s a): the orientation is unchanged (no 4 × 4 product).
        const double s = p.scalar_index >= 0 ? data.chi.scalars[p.scalar_index] : p.value;
        X_next.linear() = X_i.linear();
        X_next.translation() = X_i.translation() + X_i.linear() * (s * p.axis);
        break;
      }
      case ElementKind::kQuaternion: {
        const Eigen::Quaterniond& Q = p.role == Role::kFeature ? data.chi.Q : p.Q_value;
        X_next.linear() = X_i.linear() * Q.toRotationMatrix();
        X_next.translation() = X_i.translation();
        break;
      }
      case ElementKind::kFixed:
        // Eigen's Isometry product, written out: no copy of the constant pose.
        X_next.linear() = X_i.linear() * p.X_fixed.linear();
        X_next.translation() = X_i.linear() * p.X_fixed.translation() + X_i.translation();
        break;
      case ElementKind::kRotation: X_next = X_i * local_transform(p, data.chi); break;
      case ElementKind::kEuler: break;  // never in a compiled chain (ElementKind)
    }
  }
}

void update_translations_from(const FeatureChain& chain, ChainData& data, int first) {
  // The translation lines of update_frames_from, term for term, so that the frames come
  // out as a full recomputation would give them; the rotations are those already stored.
  const std::vector<Primitive>& prims = chain.primitives();
  for (std::size_t i = static_cast<std::size_t>(std::max(first, 0)); i < prims.size(); ++i) {
    const Primitive& p = prims[i];
    const Eigen::Isometry3d& X_i = data.X_W_frame[i];
    Eigen::Isometry3d& X_next = data.X_W_frame[i + 1];
    switch (p.type) {
      case ElementKind::kTranslation: {
        const double s = p.scalar_index >= 0 ? data.chi.scalars[p.scalar_index] : p.value;
        X_next.translation() = X_i.translation() + X_i.linear() * (s * p.axis);
        break;
      }
      case ElementKind::kFixed:
        X_next.translation() = X_i.linear() * p.X_fixed.translation() + X_i.translation();
        break;
      case ElementKind::kQuaternion:
      case ElementKind::kRotation:  // a rotation about frame i's origin keeps it
        X_next.translation() = X_i.translation();
        break;
      case ElementKind::kEuler: break;  // never in a compiled chain (ElementKind)
    }
  }
}

void update_named_frames(const FeatureChain& chain, ChainData& data) {
  data.X_W_o1 = data.X_W_frame.front();
  data.X_W_f1 = data.X_W_frame[static_cast<std::size_t>(chain.frame_f1())];
  data.X_W_f2 = data.X_W_frame[static_cast<std::size_t>(chain.frame_f2())];
  data.X_W_o2 = data.X_W_frame.back();
  // X_W_o1⁻¹ X_W_o2 as Eigen's inverse(Isometry) and product evaluate it, term for term,
  // without the two 4 × 4 temporaries.
  const Eigen::Matrix3d R_o1_W = data.X_W_o1.linear().transpose();
  const Eigen::Vector3d p_o1_W = -R_o1_W * data.X_W_o1.translation();
  data.X_o1_o2.linear() = R_o1_W * data.X_W_o2.linear();
  data.X_o1_o2.translation() = R_o1_W * data.X_W_o2.translation() + p_o1_W;
}

void update_jacobian(const FeatureChain& chain, ChainData& data) {
  const Eigen::Vector3d p_end = data.X_W_frame.back().translation();
  const std::vector<Primitive>& prims = chain.primitives();
  for (std::size_t i = 0; i < prims.size(); ++i) {
    const Primitive& p = prims[i];
    if (p.role != Role::kFeature) continue;
    const Eigen::Isometry3d& X_before = data.X_W_frame[i];
    // t̄: from the rotation point (origin of the frame before the primitive, which a
    // rotation leaves in place) to the chain's end o2.
    const Eigen::Vector3d t_bar = p_end - X_before.translation();
    const int c = p.velocity_index;
    switch (p.type) {
      case ElementKind::kTranslation: {
        data.J_f.col(c).head<3>() = X_before.linear() * p.axis;
        data.J_f.col(c).tail<3>().setZero();
        break;
      }
      case ElementKind::kRotation: {
        const Eigen::Vector3d a = X_before.linear() * p.axis;
        data.J_f.col(c).head<3>() = a.cross(t_bar);
        data.J_f.col(c).tail<3>() = a;
        break;
      }
      case ElementKind::kQuaternion: {
        // Eq. (3): J_Q = [x×t̄ y×t̄ z×t̄; x y z] with x, y, z the axes of the frame that the
        // quaternion describes (the frame after it), because its velocity coordinates are
        // the angular velocity in Q's local axes.
        const Eigen::Matrix3d& axes = data.X_W_frame[i + 1].linear();
        for (int k = 0; k < 3; ++k) {
          data.J_f.col(c + k).head<3>() = axes.col(k).cross(t_bar);
          data.J_f.col(c + k).tail<3>() = axes.col(k);
        }
        break;
      }
      case ElementKind::kFixed:
      case ElementKind::kEuler: break;  // no column (kEuler is never in a compiled chain)
    }
  }
}

void update_kinematics_and_jacobian(const FeatureChain& chain, ChainData& data) {
  update_kinematics(chain, data);
  update_jacobian(chain, data);
}

void integrate(const FeatureChain& chain, FeatureCoordinates& chi, const Eigen::VectorXd& chidot, double h) {
  for (const Primitive& p : chain.primitives()) {
    if (p.role != Role::kFeature) continue;
    if (p.type == ElementKind::kQuaternion) {
      chi.Q = geometry::integrate_local(chi.Q, chidot.segment<3>(p.velocity_index), h);
    } else {
      chi.scalars[p.scalar_index] += h * chidot[p.velocity_index];
    }
  }
}

Eigen::Quaterniond element_rotation(const FeatureChain& chain, const ChainData& data, int element) {
  const Eigen::Matrix3d R =
      data.X_W_frame[static_cast<std::size_t>(chain.element_frame_before(element))].linear().transpose() *
      data.X_W_frame[static_cast<std::size_t>(chain.element_frame_after(element))].linear();
  const Element& e = chain.elements()[static_cast<std::size_t>(element)];
  if (e.num_primitives == 1 &&
      chain.primitives()[static_cast<std::size_t>(e.first_primitive)].type == ElementKind::kQuaternion) {
    // Return the coordinate itself (not a re-extraction) so that its sign is preserved.
    const Primitive& p = chain.primitives()[static_cast<std::size_t>(e.first_primitive)];
    return p.role == Role::kFeature ? data.chi.Q : p.Q_value;
  }
  return Eigen::Quaterniond(R).normalized();
}

geometry::EulerDecomposition euler_readout(const FeatureChain& chain, const ChainData& data, int element) {
  if (element < 0 || element >= static_cast<int>(chain.elements().size()) ||
      chain.elements()[static_cast<std::size_t>(element)].kind != ElementKind::kEuler) {
    throw std::invalid_argument("feature chain: euler_readout of element #" + std::to_string(element) +
                                ", which is not an Euler triple");
  }
  const Element& e = chain.elements()[static_cast<std::size_t>(element)];
  if (e.num_primitives == 3) {
    geometry::EulerDecomposition out;
    for (int k = 0; k < 3; ++k) {
      out.angles[k] =
          data.chi.scalars[chain.primitives()[static_cast<std::size_t>(e.first_primitive + k)].scalar_index];
    }
    out.distance_to_singularity = geometry::euler_singularity_distance(e.sequence, out.angles);
    out.singular = out.distance_to_singularity <= 1e-9;
    return out;
  }
  return geometry::decompose_euler(e.sequence, element_rotation(chain, data, element));
}

Eigen::Isometry3d chain_pose(const FeatureChain& chain, const FeatureCoordinates& chi) {
  ChainData data(chain);
  data.chi = chi;
  update_kinematics(chain, data);
  return data.X_W_o2;
}

}  // namespace quatasc::chain
