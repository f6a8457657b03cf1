#include "diff_drive_nav/core/spline_reference.h"

#include <cmath>

namespace diff_drive_nav
{
std::vector<Pose2D> waypointPoses(const SplineTrajectory& trajectory)
{
  const std::size_t count = trajectory.knotTimes().size();
  std::vector<Pose2D> poses(count);
  for (std::size_t i = 0; i < count; ++i)
  {
    const Eigen::Vector2d here = trajectory.waypoint(i);
    poses[i].x = here.x();
    poses[i].y = here.y();
    if (i + 1 < count)
    {
      const Eigen::Vector2d towards_next = trajectory.waypoint(i + 1) - here;
      poses[i].theta = std::atan2(towards_next.y(), towards_next.x());
    }
  }
  poses.back().theta = trajectory.finalHeading();
  return poses;
}

}  // namespace diff_drive_nav
