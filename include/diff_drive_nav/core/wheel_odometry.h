/// \file
/// Wheel odometry: the pose of the robot in the odom frame from the two encoder positions,
/// integrated as exact arcs (each step's wheel increments define one arc).
#pragma once

#include "diff_drive_nav/core/robot_params.h"
#include "diff_drive_nav/core/types.h"

namespace diff_drive_nav
{
/// Integrates encoder positions into a pose. The first sample only sets the reference
/// positions; every later one moves the pose along the arc its wheel increments describe.
class WheelOdometry
{
public:
  explicit WheelOdometry(const DiffDriveGeometry& geometry);

  /// Forgets the reference positions and sets the pose (default: the odom origin).
  void reset(const Pose2D& pose = Pose2D());

  /// Adds one encoder sample.
  /// \param positions  Absolute wheel angles (right, left) [rad]
  /// \param dt         Time since the previous sample [s]; the twist is the increment over dt
  ///                   (dt <= 0 leaves the twist as it was)
  /// \return false for the first sample after reset (nothing integrated yet)
  bool update(const WheelAngles& positions, double dt);

  const Pose2D& pose() const { return pose_; }
  /// Body twist of the last step (v [m/s], omega [rad/s]).
  const Twist2D& twist() const { return twist_; }
  /// Total distance driven by the robot centre, |arc length| summed [m].
  double distance() const { return distance_; }

private:
  DiffDriveGeometry geometry_;
  Pose2D pose_;
  Twist2D twist_;
  WheelAngles last_positions_;
  bool has_reference_ = false;
  double distance_ = 0.0;
};

}  // namespace diff_drive_nav
