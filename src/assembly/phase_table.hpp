#pragma once
// The learned feed-forward tables are in phase (the task's own time in a state): reading
// one at a fractional sample, linearly between its entries, 0 outside it.

#include <cstddef>
#include <vector>

namespace quatasc::assembly {

inline double phase_lerp(const std::vector<double>& u, double phase) noexcept {
  if (!(phase >= 0)) return 0.0;
  const std::size_t i = static_cast<std::size_t>(phase);
  if (i >= u.size()) return 0.0;
  const double f = phase - static_cast<double>(i);
  const double next = i + 1 < u.size() ? u[i + 1] : 0.0;
  return f == 0.0 ? u[i] : u[i] + f * (next - u[i]);
}

}  // namespace quatasc::assembly
