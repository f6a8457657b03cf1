#include "diff_drive_nav/core/wheel_odometry.h"

#include <cmath>

#include "diff_drive_nav/core/kinematics.h"

namespace diff_drive_nav
{
WheelOdometry::WheelOdometry(const DiffDriveGeometry& geometry) : geometry_(geometry) {}

void WheelOdometry::reset(const Pose2D& pose)
{
  pose_ = pose;
  twist_ = Twist2D();
  has_reference_ = false;
  distance_ = 0.0;
}

bool WheelOdometry::update(const WheelAngles& positions, double dt)
{
  if (!has_reference_)
  {
    last_positions_ = positions;
    has_reference_ = true;
    return false;
  }
  // The forward kinematics are linear, so applied to the angle increments they give the arc
  // length and the turn of this step; integrated over a unit time that is the exact arc.
  const WheelSpeeds increments{positions.right - last_positions_.right,
                               positions.left - last_positions_.left};
  last_positions_ = positions;
  const Twist2D arc = forwardKinematics(geometry_, increments);
  pose_ = integrateUnicycle(pose_, arc, 1.0);
  distance_ += std::abs(arc.v);
  if (dt > 0.0)
    twist_ = {arc.v / dt, arc.omega / dt};
  return true;
}

}  // namespace diff_drive_nav
