#pragma once
/// \file
/// Counters of a UDP link (EGM or RDT) and a fixed-bin latency histogram, both
/// allocation-free after construction.

#include <array>
#include <cstdint>

namespace quatasc::hardware {

/// Loop latency (robot message received → answer sent) in 10 µs bins up to 50 ms; longer
/// ones land in the last bin (the worst value is kept exactly beside it).
class LatencyHistogram {
 public:
  static constexpr int kBins = 5000;
  static constexpr double kBinWidth = 10e-6;  ///< [s]
  /// Adds one latency [s] (negative or NaN counts as 0).
  void add(double seconds);
  std::uint64_t count() const { return count_; }
  /// Worst latency added [s] (0 when empty).
  double worst() const { return worst_; }
  /// The q-quantile (0 < q ≤ 1) as the upper edge of its bin [s]; 0 when empty.
  double quantile(double q) const;

 private:
  std::array<std::uint32_t, kBins> bins_{};
  std::uint64_t count_ = 0;
  double worst_ = 0.0;
};

/// What a client has seen on its link since configuration.
struct LinkStatistics {
  std::uint64_t received = 0;            ///< datagrams accepted (right peer, well-formed, in order)
  std::uint64_t lost = 0;                ///< sequence numbers skipped between accepted datagrams
  std::uint64_t late = 0;                ///< accepted datagrams that came more than 1.5 periods after the previous one
  std::uint64_t out_of_order = 0;        ///< dropped: sequence number not after the last accepted (duplicates too)
  std::uint64_t rejected_peer = 0;       ///< dropped: not from the configured peer address and port
  std::uint64_t rejected_malformed = 0;  ///< dropped: wrong size, not parseable, wrong joint count, non-finite
  std::uint64_t sent = 0;                ///< datagrams sent (answers, requests)
  std::uint64_t send_failures = 0;       ///< sends the system did not take
  std::uint64_t deadline_misses = 0;     ///< answers sent more than one period after their message arrived
};

}  // namespace quatasc::hardware
