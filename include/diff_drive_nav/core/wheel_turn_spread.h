/// \file
/// The simulator's mode wheels, ROS-free: the wheels turn elsewhere (behind a motor board) and
/// their true angles arrive as messages at the board's rate; the physics steps run faster. The
/// turn between two messages is spread evenly over the steps of one message period, so that the
/// true twist stays smooth between messages and each share is an arc of the same curvature.
/// After a gap in the messages, the whole gap's turn is one arc (at most kMaxSpreadPeriod).
#pragma once

#include "diff_drive_nav/core/types.h"

namespace diff_drive_nav
{
class WheelTurnSpread
{
public:
  /// The longest period a turn is spread over [s].
  static constexpr double kMaxSpreadPeriod = 0.1;

  /// \param dt  Physics step [s], > 0
  /// \throws std::invalid_argument when dt is not positive
  explicit WheelTurnSpread(double dt);

  /// The wheels' true angles (right, left) [rad] at time [s]. The first one only sets the
  /// reference; each later one adds its turn to what is still pending and spreads the sum over
  /// as many steps as the time since the last message (at least one step, at most
  /// kMaxSpreadPeriod).
  void report(const WheelAngles& angles, double time);

  /// The wheel speeds (right, left) [rad/s] of the next step, which lasts step [s] (> 0): the
  /// next share of the pending turn; zero when nothing is pending.
  WheelSpeeds next(double step);

  /// Steps left to spread the pending turn over.
  int stepsLeft() const { return steps_left_; }

private:
  double dt_;
  bool received_ = false;
  WheelAngles angles_;   ///< Of the last message [rad]
  double time_ = 0.0;    ///< Of the last message [s]
  WheelAngles pending_;  ///< Turn not yet applied [rad]
  int steps_left_ = 0;
};

}  // namespace diff_drive_nav
