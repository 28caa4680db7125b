#pragma once
/// \file
/// The missing-message policy of a loop paced by the robot's messages (issue 17): no robot
/// message for more than `hold_periods` periods (default 2) commands q̇ = 0 (EgmClient::hold);
/// more than `stop_periods` (default 25, i.e. 100 ms at 4 ms) ends the task in its safe stop.
/// Allocation-free and throw-free after construction.

namespace quatasc::hardware {

/// What the loop must do now.
enum class LinkState {
  kOk,    ///< messages are arriving: answer them
  kHold,  ///< none for more than hold_periods: command zero speed
  kLost,  ///< none for more than stop_periods: safe stop
};

const char* to_string(LinkState s);

class LinkWatchdog {
 public:
  /// Throws std::invalid_argument unless period is finite and > 0 and
  /// 0 < hold_periods < stop_periods.
  explicit LinkWatchdog(double period, int hold_periods = 2, int stop_periods = 25);

  /// The state for `since_last_message` [s] without a message; kLost latches.
  LinkState update(double since_last_message);
  /// How long to wait for a message before the next update [s]: up to the next threshold.
  double wait_time(double since_last_message) const;
  bool lost() const { return lost_; }
  double hold_after() const { return hold_after_; }  ///< [s]
  double stop_after() const { return stop_after_; }  ///< [s]

 private:
  double hold_after_, stop_after_;
  bool lost_ = false;
};

}  // namespace quatasc::hardware
