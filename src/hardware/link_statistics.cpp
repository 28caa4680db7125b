#include <quatasc/hardware/link_statistics.hpp>

#include <cmath>

namespace quatasc::hardware {

void LatencyHistogram::add(double seconds) {
  if (!(seconds > 0.0)) seconds = 0.0;
  const double b = std::floor(seconds / kBinWidth);
  const int bin = b >= kBins - 1 ? kBins - 1 : static_cast<int>(b);
  ++bins_[static_cast<std::size_t>(bin)];
  ++count_;
  if (seconds > worst_) worst_ = seconds;
}

double LatencyHistogram::quantile(double q) const {
  if (count_ == 0) return 0.0;
  const double target = std::ceil(q * static_cast<double>(count_));
  std::uint64_t seen = 0;
  for (int b = 0; b < kBins; ++b) {
    seen += bins_[static_cast<std::size_t>(b)];
    if (static_cast<double>(seen) >= target) return b == kBins - 1 ? worst_ : (b + 1) * kBinWidth;
  }
  return worst_;
}

}  // namespace quatasc::hardware
