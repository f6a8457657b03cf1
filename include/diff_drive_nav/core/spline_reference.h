/// \file
/// The spline of /trajectory (SplineTrajectory) as the controller's reference robot.
#pragma once

#include <utility>
#include <vector>

#include "diff_drive_nav/core/motion_controller.h"
#include "diff_drive_nav/core/spline_trajectory.h"

namespace diff_drive_nav
{
/// Adapts a non-empty SplineTrajectory to the ReferenceTrajectory the controller tracks.
class SplineReference : public ReferenceTrajectory
{
public:
  /// \pre !trajectory.empty()
  explicit SplineReference(SplineTrajectory trajectory) : trajectory_(std::move(trajectory)) {}

  double duration() const override { return trajectory_.duration(); }

  ReferenceState at(double t) const override
  {
    const TrajectoryPoint point = trajectory_.evaluate(t);
    return {point.pose(), point.linear_speed, point.angular_speed};
  }

  const SplineTrajectory& trajectory() const { return trajectory_; }

private:
  SplineTrajectory trajectory_;
};

/// The trajectory's waypoints as goal poses for the point-to-point modes: each heading points
/// to the next waypoint, the last one's is the trajectory's final heading.
/// \pre !trajectory.empty()
std::vector<Pose2D> waypointPoses(const SplineTrajectory& trajectory);

}  // namespace diff_drive_nav
