/// \file
/// The structured J_f⁻¹ (see quatasc/chain/jacobian_structure.hpp).

#include <quatasc/chain/jacobian_structure.hpp>

#include <quatasc/chain/kinematics.hpp>

#include <cmath>

namespace quatasc::chain {

JacobianLayout jacobian_layout(const FeatureChain& chain) {
  JacobianLayout layout;
  if (chain.num_velocities() != 6 || !chain.has_feature_quaternion()) return layout;
  int translations = 0;
  for (std::size_t i = 0; i < chain.primitives().size(); ++i) {
    const Primitive& p = chain.primitives()[i];
    if (p.role != Role::kFeature) continue;
    if (p.type == ElementKind::kTranslation) {
      if (translations == 3) return JacobianLayout{};
      layout.translation_primitives[static_cast<std::size_t>(translations)] = static_cast<int>(i);
      layout.translation_columns[static_cast<std::size_t>(translations++)] = p.velocity_index;
    } else if (p.type == ElementKind::kQuaternion) {
      layout.quaternion_column = p.velocity_index;
      layout.quaternion_frame = static_cast<int>(i);
    } else {
      return JacobianLayout{};  // a feature rotation: no such structure
    }
  }
  layout.translations_and_quaternion = translations == 3 && layout.quaternion_column >= 0;
  return layout;
}

double StructuredInverse::sigma_min() const {
  const double k = t_bar.norm();
  return 2.0 / (std::sqrt(k * k + 4.0) + k);
}

bool structured_inverse(const FeatureChain& chain, const JacobianLayout& layout, const ChainData& data,
                        StructuredInverse& out) noexcept {
  if (!layout.translations_and_quaternion) return false;
  Eigen::Matrix3d T;  // translation axes in W, as columns (J_f's, kinematics.cpp)
  for (std::size_t k = 0; k < 3; ++k) {
    const auto i = static_cast<std::size_t>(layout.translation_primitives[k]);
    T.col(static_cast<Eigen::Index>(k)) = data.X_W_frame[i].linear() * chain.primitives()[i].axis;
  }
  // Tᵀ is T's inverse only for orthonormal axes; the tolerance is far above rounding and far
  // below any deliberately skewed axis.
  if (!((T.transpose() * T - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() <= 1e-9)) return false;
  out.Tt = T.transpose();
  out.Wt = data.X_W_frame[static_cast<std::size_t>(layout.quaternion_frame + 1)].linear().transpose();
  out.t_bar = data.X_W_frame.back().translation() -
              data.X_W_frame[static_cast<std::size_t>(layout.quaternion_frame)].translation();
  return true;
}

void apply_structured_inverse(const JacobianLayout& layout, const StructuredInverse& inverse, const Vector6d& e,
                              Eigen::Ref<Eigen::VectorXd> delta) noexcept {
  const Eigen::Vector3d e_v = e.head<3>(), e_w = e.tail<3>();
  const Eigen::Vector3d translation = inverse.Tt * (e_v + inverse.t_bar.cross(e_w));
  const Eigen::Vector3d rotation = inverse.Wt * e_w;
  for (int r = 0; r < 3; ++r) {
    delta[layout.translation_columns[static_cast<std::size_t>(r)]] = translation[r];
    delta[layout.quaternion_column + r] = rotation[r];
  }
}

}  // namespace quatasc::chain
