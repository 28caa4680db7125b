#include "conformance_problems.hpp"

#include "support/random.hpp"

#include <algorithm>

namespace quatasc::test {

namespace {

using qp::kInf;

// Accumulates rows, bounds and multipliers around a chosen optimum x*, then sets g.
class Builder {
 public:
  Builder(Random& rng, int n, bool diagonal) : rng_(rng), n_(n), diagonal_(diagonal) {
    if (diagonal) {
      H_ = Eigen::MatrixXd::Zero(n, n);
      for (int i = 0; i < n; ++i) H_(i, i) = rng.uniform(0.5, 10.0);
    } else {
      Eigen::MatrixXd B(n, n);
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) B(i, j) = rng.normal();
      H_ = B.transpose() * B / n;
      H_.diagonal().array() += rng.uniform(0.1, 1.0);
    }
    x_ = rng.uniform_vector(n, -1.0, 1.0);
    l_ = Eigen::VectorXd::Constant(n, -kInf);
    u_ = Eigen::VectorXd::Constant(n, kInf);
    zb_ = Eigen::VectorXd::Zero(n);
  }

  int n() const { return n_; }
  const Eigen::VectorXd& x() const { return x_; }
  // Equality-like constraints so far (A_eq rows, C rows with l = u, fixed variables):
  // Ipopt needs fewer than n of them, so the generator keeps below that.
  int equality_count() const { return equality_count_; }
  bool room_for_equality() const { return equality_count_ < n_ - 1; }

  Eigen::RowVectorXd random_row() {
    Eigen::RowVectorXd r(n_);
    for (int j = 0; j < n_; ++j) r[j] = rng_.normal();
    return r;
  }
  double multiplier(double zero_probability) {
    return rng_.uniform(0, 1) < zero_probability ? 0.0 : rng_.uniform(0.1, 2.0);
  }

  void equality(const Eigen::RowVectorXd& a, double y) {
    eq_.push_back(a);
    b_.push_back(a.dot(x_));
    y_.push_back(y);
    ++equality_count_;
  }
  void equality_with_b(const Eigen::RowVectorXd& a, double b) {
    eq_.push_back(a);
    b_.push_back(b);
    y_.push_back(0.0);
    ++equality_count_;
  }
  // side: +1 active upper, −1 active lower, 0 inactive, 2 equality row of C.
  void row(const Eigen::RowVectorXd& c, int side, double zero_probability, double margin = 0.1) {
    const double v = c.dot(x_);
    double lo, hi, z = 0.0;
    switch (side) {
      case 1:
        hi = v;
        lo = rng_.uniform(0, 1) < 0.5 ? -kInf : v - rng_.uniform(0.5, 2.0);
        z = multiplier(zero_probability);
        break;
      case -1:
        lo = v;
        hi = rng_.uniform(0, 1) < 0.5 ? kInf : v + rng_.uniform(0.5, 2.0);
        z = -multiplier(zero_probability);
        break;
      case 2:
        lo = hi = v;
        z = rng_.normal();
        ++equality_count_;
        break;
      default:
        lo = rng_.uniform(0, 1) < 0.3 ? -kInf : v - rng_.uniform(margin, 2.0);
        hi = rng_.uniform(0, 1) < 0.3 ? kInf : v + rng_.uniform(margin, 2.0);
        break;
    }
    raw_row(c, lo, hi, z);
  }
  void raw_row(const Eigen::RowVectorXd& c, double lo, double hi, double z) {
    C_.push_back(c);
    lc_.push_back(lo);
    uc_.push_back(hi);
    zc_.push_back(z);
  }
  // side as for row(); 3 = free, 4 = fixed.
  void bound(int i, int side, double zero_probability, double margin = 0.1) {
    const double v = x_[i];
    switch (side) {
      case 1:
        u_[i] = v;
        l_[i] = rng_.uniform(0, 1) < 0.5 ? -kInf : v - rng_.uniform(0.5, 2.0);
        zb_[i] = multiplier(zero_probability);
        break;
      case -1:
        l_[i] = v;
        u_[i] = rng_.uniform(0, 1) < 0.5 ? kInf : v + rng_.uniform(0.5, 2.0);
        zb_[i] = -multiplier(zero_probability);
        break;
      case 3:
        l_[i] = -kInf;
        u_[i] = kInf;
        zb_[i] = 0;
        break;
      case 4:
        l_[i] = u_[i] = v;
        zb_[i] = rng_.normal();
        ++equality_count_;
        break;
      default:
        l_[i] = rng_.uniform(0, 1) < 0.3 ? -kInf : v - rng_.uniform(margin, 2.0);
        u_[i] = rng_.uniform(0, 1) < 0.3 ? kInf : v + rng_.uniform(margin, 2.0);
        zb_[i] = 0;
        break;
    }
  }
  // Active C rows so far with side (+1 upper / −1 lower), as indices.
  std::vector<int> active_rows(int side) const {
    std::vector<int> r;
    for (std::size_t k = 0; k < C_.size(); ++k) {
      const double v = C_[k].dot(x_);
      if (lc_[k] != uc_[k] && ((side > 0 && uc_[k] == v) || (side < 0 && lc_[k] == v)))
        r.push_back(static_cast<int>(k));
    }
    return r;
  }
  const Eigen::RowVectorXd& c_row(int k) const { return C_[k]; }
  double c_lo(int k) const { return lc_[k]; }
  double c_hi(int k) const { return uc_[k]; }
  const Eigen::RowVectorXd& eq_row(int k) const { return eq_[k]; }
  double eq_b(int k) const { return b_[k]; }
  int eq_rows() const { return static_cast<int>(eq_.size()); }
  Random& rng() { return rng_; }

  // The problem with g chosen so that (x*, y, z_c, z_b) satisfies stationarity.
  qp::Problem build(bool set_g_from_kkt = true) const {
    qp::Problem p(qp::Dimensions{n_, static_cast<int>(eq_.size()), static_cast<int>(C_.size())});
    p.H = H_;
    p.hessian_is_diagonal = diagonal_;
    Eigen::VectorXd grad = H_ * x_ + zb_;
    for (std::size_t k = 0; k < eq_.size(); ++k) {
      p.A_eq.row(k) = eq_[k];
      p.b_eq[k] = b_[k];
      grad += y_[k] * eq_[k].transpose();
    }
    for (std::size_t k = 0; k < C_.size(); ++k) {
      p.C.row(k) = C_[k];
      p.l_c[k] = lc_[k];
      p.u_c[k] = uc_[k];
      grad += zc_[k] * C_[k].transpose();
    }
    p.l = l_;
    p.u = u_;
    p.g = set_g_from_kkt ? Eigen::VectorXd(-grad) : Eigen::VectorXd(rng_.uniform_vector(n_, -1.0, 1.0));
    return p;
  }

 private:
  Random& rng_;
  int n_;
  bool diagonal_;
  Eigen::MatrixXd H_;
  Eigen::VectorXd x_, l_, u_, zb_;
  std::vector<Eigen::RowVectorXd> eq_, C_;
  std::vector<double> b_, y_, lc_, uc_, zc_;
  int equality_count_ = 0;
};

int pick_side(Random& rng, double upper, double lower, double equality) {
  const double r = rng.uniform(0, 1);
  if (r < upper) return 1;
  if (r < upper + lower) return -1;
  if (r < upper + lower + equality) return 2;
  return 0;
}

// Equality rows, some duplicated or combined from others (consistent right-hand sides).
void add_equalities(Builder& b, int count, bool degenerate) {
  for (int k = 0; k < count && b.room_for_equality(); ++k) b.equality(b.random_row(), b.rng().normal());
  if (!degenerate) return;
  Random& rng = b.rng();
  if (b.eq_rows() >= 1 && b.room_for_equality()) {  // duplicate
    const int k = rng.integer(0, b.eq_rows() - 1);
    b.equality_with_b(b.eq_row(k), b.eq_b(k));
  }
  if (b.eq_rows() >= 2 && b.room_for_equality()) {  // dependent: a combination of two rows
    const int i = rng.integer(0, b.eq_rows() - 1), j = rng.integer(0, b.eq_rows() - 1);
    const double a = rng.uniform(-2, 2), c = rng.uniform(-2, 2);
    b.equality_with_b(a * b.eq_row(i) + c * b.eq_row(j), a * b.eq_b(i) + c * b.eq_b(j));
  }
}

ConformanceQp equality_only(Random& rng) {
  const int n = rng.integer(2, 10);
  Builder b(rng, n, rng.uniform(0, 1) < 0.4);
  add_equalities(b, rng.integer(1, n - 1), rng.uniform(0, 1) < 0.5);
  // Rows with both sides infinite are no constraints: they must not count as inequalities.
  if (rng.uniform(0, 1) < 0.25) b.raw_row(b.random_row(), -kInf, kInf, 0.0);
  return {"", ConformanceKind::kEqualityOnly, b.build(), b.x()};
}

ConformanceQp mixed(Random& rng) {
  const int n = rng.integer(2, 12);
  Builder b(rng, n, rng.uniform(0, 1) < 0.3);
  add_equalities(b, rng.integer(0, n / 3), false);
  const int n_ineq = rng.integer(0, 2 * n);
  for (int k = 0; k < n_ineq; ++k) {
    int side = pick_side(rng, 0.25, 0.25, 0.1);
    if (side == 2 && !b.room_for_equality()) side = 0;
    b.row(b.random_row(), side, 0.2);
  }
  for (int i = 0; i < n; ++i) {
    const double r = rng.uniform(0, 1);
    int side = r < 0.2 ? 1 : r < 0.4 ? -1 : r < 0.7 ? 0 : r < 0.95 ? 3 : 4;
    if (side == 4 && !b.room_for_equality()) side = 0;
    b.bound(i, side, 0.2);
  }
  return {"", ConformanceKind::kMixed, b.build(), b.x()};
}

ConformanceQp degenerate(Random& rng) {
  const int n = rng.integer(3, 12);
  Builder b(rng, n, rng.uniform(0, 1) < 0.3);
  add_equalities(b, rng.integer(1, std::max(1, n / 3)), true);
  const int n_ineq = rng.integer(2, n + 2);
  for (int k = 0; k < n_ineq; ++k) b.row(b.random_row(), k % 2 ? 1 : -1, 0.3);
  for (int i = 0; i < n; ++i) b.bound(i, rng.uniform(0, 1) < 0.4 ? (rng.uniform(0, 1) < 0.5 ? 1 : -1) : 0, 0.5);
  // Duplicated active rows (the duplicate carries a zero multiplier here; any split is optimal).
  for (int side : {1, -1}) {
    const auto active = b.active_rows(side);
    if (active.empty()) continue;
    const int k = active[static_cast<std::size_t>(rng.integer(0, static_cast<int>(active.size()) - 1))];
    b.raw_row(b.c_row(k), b.c_lo(k), b.c_hi(k), 0.0);
  }
  // Dependent active rows: a positive combination of two rows active at their upper side is
  // active at its own upper side (zero multiplier); the same scaled by −1 at its lower side.
  const auto upper = b.active_rows(1);
  if (upper.size() >= 2) {
    const double a = rng.uniform(0.2, 2), c = rng.uniform(0.2, 2);
    const Eigen::RowVectorXd r = a * b.c_row(upper[0]) + c * b.c_row(upper[1]);
    const double v = r.dot(b.x());
    b.raw_row(r, rng.uniform(0, 1) < 0.5 ? -kInf : v - 1.0, v, 0.0);
    b.raw_row(-r, -v, kInf, 0.0);
  }
  // A row dependent on an active row and the bounds' directions: r = c_k + Σ ±e_i over
  // active bounds, signed so that r is active at its upper side when they are.
  // (Not a row parallel to an equality row: that makes the multiplier set unbounded —
  // MFCQ fails — and an interior point's multipliers diverge: Ipopt ends "acceptable" with
  // |z| ~ 1e6 and complementarity ~ 1e-5 on such a row.)
  if (!upper.empty()) {
    Eigen::RowVectorXd r = b.c_row(upper[0]);
    const qp::Problem so_far = b.build();
    for (int i = 0; i < n; ++i) {
      if (so_far.u[i] == b.x()[i] && so_far.l[i] != so_far.u[i]) r[i] += 1.0;
      if (so_far.l[i] == b.x()[i] && so_far.l[i] != so_far.u[i]) r[i] -= 1.0;
    }
    const double v = r.dot(b.x());
    b.raw_row(r, v - rng.uniform(0.5, 2), v, 0.0);
  }
  return {"", ConformanceKind::kDegenerate, b.build(), b.x()};
}

ConformanceQp many_bounds(Random& rng) {
  const int n = rng.integer(4, 12);
  Builder b(rng, n, rng.uniform(0, 1) < 0.5);
  add_equalities(b, rng.integer(0, 2), false);
  for (int i = 0; i < n; ++i) b.bound(i, rng.uniform(0, 1) < 0.8 ? (rng.uniform(0, 1) < 0.5 ? 1 : -1) : 0, 0.3);
  // Active rows on top of the active bounds: more active constraints than variables.
  const int n_ineq = rng.integer(1, n / 2 + 1);
  for (int k = 0; k < n_ineq; ++k) b.row(b.random_row(), rng.uniform(0, 1) < 0.5 ? 1 : -1, 0.3);
  return {"", ConformanceKind::kManyBounds, b.build(), b.x()};
}

ConformanceQp inactive_bounds(Random& rng) {
  const int n = rng.integer(2, 10);
  Builder b(rng, n, rng.uniform(0, 1) < 0.5);
  add_equalities(b, rng.integer(1, n - 1), false);
  for (int k = 0; k < rng.integer(1, n); ++k) b.row(b.random_row(), 0, 0.0, 0.2);
  for (int i = 0; i < n; ++i) b.bound(i, 0, 0.0, 0.2);
  return {"", ConformanceKind::kInactiveBounds, b.build(), b.x()};
}

ConformanceQp infeasible(Random& rng, int variant) {
  const int n = rng.integer(2, 8);
  Builder b(rng, n, rng.uniform(0, 1) < 0.3);
  switch (variant % 4) {
    case 0: {  // c·x ≥ 1 and c·x ≤ −1
      const Eigen::RowVectorXd c = b.random_row();
      b.raw_row(c, 1.0, kInf, 0.0);
      b.row(b.random_row(), 0, 0.0);
      b.raw_row(c, -kInf, -1.0, 0.0);
      break;
    }
    case 1: {  // Σx = 3n with −1 ≤ x ≤ 1
      b.equality_with_b(Eigen::RowVectorXd::Ones(n), 3.0 * n);
      for (int i = 0; i < n; ++i) b.bound(i, 3, 0.0);
      for (int i = 0; i < n; ++i) b.raw_row(Eigen::RowVectorXd::Unit(n, i), -kInf, kInf, 0.0);
      break;
    }
    case 2: {  // inconsistent duplicated equality rows (equality only: pinv must see it too)
      const Eigen::RowVectorXd a = b.random_row();
      b.equality_with_b(a, 1.0);
      if (n > 2) b.equality(b.random_row(), 0.0);
      b.equality_with_b(a, 1.5);
      break;
    }
    default: {  // x0 + x1 ≥ 3 with x ≤ 1
      Eigen::RowVectorXd c = Eigen::RowVectorXd::Zero(n);
      c[0] = c[1] = 1.0;
      b.raw_row(c, 3.0, kInf, 0.0);
      b.bound(0, 1, 0.0);
      b.bound(1, 1, 0.0);
      break;
    }
  }
  qp::Problem p = b.build(false);
  if (variant % 4 == 1) {
    p.l.setConstant(-1.0);
    p.u.setConstant(1.0);
  } else if (variant % 4 == 3) {
    p.u[0] = p.u[1] = 1.0;
  }
  return {"", ConformanceKind::kInfeasible, std::move(p), Eigen::VectorXd()};
}

}  // namespace

const char* to_string(ConformanceKind kind) {
  switch (kind) {
    case ConformanceKind::kEqualityOnly: return "equality only";
    case ConformanceKind::kMixed: return "mixed";
    case ConformanceKind::kDegenerate: return "degenerate";
    case ConformanceKind::kManyBounds: return "many active bounds";
    case ConformanceKind::kInactiveBounds: return "inactive bounds";
    case ConformanceKind::kInfeasible: return "infeasible";
  }
  return "?";
}

std::vector<ConformanceQp> conformance_problems(int count, unsigned first_seed) {
  std::vector<ConformanceQp> out;
  for (int k = 0; k < count; ++k) {
    const unsigned seed = first_seed + static_cast<unsigned>(k);
    Random rng(seed);
    ConformanceQp q;
    switch (k % 6) {
      case 0: q = equality_only(rng); break;
      case 1: q = mixed(rng); break;
      case 2: q = degenerate(rng); break;
      case 3: q = many_bounds(rng); break;
      case 4: q = inactive_bounds(rng); break;
      default: q = infeasible(rng, k / 6); break;
    }
    q.label = "seed " + std::to_string(seed) + " (" + to_string(q.kind) + ")";
    out.push_back(std::move(q));
  }
  return out;
}

}  // namespace quatasc::test
