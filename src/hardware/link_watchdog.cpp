#include <quatasc/hardware/link_watchdog.hpp>

#include <cmath>
#include <stdexcept>
#include <string>

namespace quatasc::hardware {

const char* to_string(LinkState s) {
  switch (s) {
    case LinkState::kOk: return "ok";
    case LinkState::kHold: return "hold";
    case LinkState::kLost: return "lost";
  }
  return "unknown";
}

LinkWatchdog::LinkWatchdog(double period, int hold_periods, int stop_periods)
    : hold_after_(hold_periods * period), stop_after_(stop_periods * period) {
  if (!(std::isfinite(period) && period > 0.0))
    throw std::invalid_argument("link watchdog: period must be finite and > 0 [s], got " + std::to_string(period));
  if (!(hold_periods > 0 && hold_periods < stop_periods))
    throw std::invalid_argument("link watchdog: expected 0 < hold periods < stop periods, got " +
                                std::to_string(hold_periods) + " and " + std::to_string(stop_periods));
}

LinkState LinkWatchdog::update(double since) {
  if (lost_ || since > stop_after_) {
    lost_ = true;
    return LinkState::kLost;
  }
  return since > hold_after_ ? LinkState::kHold : LinkState::kOk;
}

double LinkWatchdog::wait_time(double since) const {
  const double next = since <= hold_after_ ? hold_after_ : stop_after_;
  // Just past the threshold, so that the update after the wait sees it crossed.
  return std::fmax(next - since, 0.0) + 1e-5;
}

}  // namespace quatasc::hardware
