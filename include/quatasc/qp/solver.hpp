#pragma once
/// \file
/// The one interface every QP backend implements (solvers/pinv, solvers/active_set,
/// solvers/ipopt). Two channels, as in OSQP: misuse (wrong sizes, solve before setup)
/// is a programming error caught at setup time; "this problem has no good answer" is a
/// Status.

#include <quatasc/qp/problem.hpp>

namespace quatasc::qp {

/// What a backend can do.
struct Capabilities {
  bool inequalities = false;  ///< honours C rows and bounds
  bool warm_start = false;    ///< uses the warm_start argument of solve()
  bool real_time_safe = false;  ///< solve() neither allocates nor blocks
};

class Solver {
 public:
  virtual ~Solver() = default;
  /// Registry name: "pinv", "active_set", "ipopt".
  virtual const char* name() const = 0;
  virtual Capabilities capabilities() const = 0;
  /// Sizes all workspaces for problems of these dimensions. May allocate and throw
  /// (std::invalid_argument for negative sizes).
  virtual void setup(const Dimensions& dims) = 0;
  /// Solves `problem` (of the dimensions given to setup()) into `solution` (resized by
  /// the caller to the same dimensions). `warm_start` is a previous solution (it may be
  /// `&solution` itself) or nullptr for a cold start. A real-time-safe backend neither
  /// allocates nor throws here; no backend throws. On any status other than kSolved,
  /// solution.x is finite (zero unless the backend documents otherwise).
  virtual Status solve(const Problem& problem, const Solution* warm_start,
                       Solution& solution) noexcept = 0;
};

}  // namespace quatasc::qp
