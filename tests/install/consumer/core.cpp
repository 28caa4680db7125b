// quatasc::core alone (found with find_package(quatasc COMPONENTS core): Eigen is its only
// dependency): an Euler sequence compiled to a quaternion and back, and a QP's objective and
// KKT residuals at a known optimum. Exits non-zero on a mismatch.
//
//   consumer_core

#include <quatasc/geometry/euler.hpp>
#include <quatasc/qp/problem.hpp>
#include <quatasc/version.hpp>

#include <cmath>
#include <cstdio>

int main() {
  using namespace quatasc;
  const Eigen::Vector3d angles(0.1, 0.2, 0.3);
  const Eigen::Quaterniond Q = geometry::euler_to_quaternion(geometry::EulerSequence::ZYZ, angles);
  const Eigen::Quaterniond Q_direct = Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitZ()) *
                                      Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()) *
                                      Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ());
  const double rotation_error = Q.angularDistance(Q_direct);

  // min ½|x|² subject to x0 + x1 = 1: x = (½, ½), y = −½, objective ¼.
  qp::Problem problem(qp::Dimensions{2, 1, 0});
  problem.A_eq << 1.0, 1.0;
  problem.b_eq << 1.0;
  qp::Solution solution;
  solution.resize(problem.dimensions());
  solution.x << 0.5, 0.5;
  solution.y_eq << -0.5;
  solution.z_b.setZero();
  const qp::KktResiduals kkt = qp::kkt_residuals(problem, solution);

  std::printf("quatasc %s core: ZYZ rotation error %.3g rad, objective %.6f, stationarity %.3g\n", kVersion,
              rotation_error, problem.objective(solution.x), kkt.stationarity);
  if (rotation_error > 1e-12 || std::abs(problem.objective(solution.x) - 0.25) > 1e-15 || kkt.stationarity > 1e-15 ||
      kkt.primal > 1e-15) {
    std::fprintf(stderr, "consumer_core: unexpected result\n");
    return 1;
  }
  return 0;
}
