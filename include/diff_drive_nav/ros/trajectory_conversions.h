/// \file
/// Conversions between the core SplineTrajectory and the package's Trajectory message
/// (msg/Trajectory.msg): exact, the message carries the same knot times and local-time
/// coefficients the generator solved for.
#pragma once

#include <ros/time.h>

#include <string>

#include "diff_drive_nav/Trajectory.h"
#include "diff_drive_nav/core/spline_trajectory.h"

namespace diff_drive_nav
{
/// The message of a trajectory whose t = 0 is start_time. An empty trajectory gives a message
/// without knots or coefficients (the controller stops).
/// \param trajectory  Core trajectory, its clock relative to start_time
/// \param frame_id    Frame of the waypoints (map)
/// \param start_time  Absolute time of t = 0; also the header stamp
Trajectory toMsg(const SplineTrajectory& trajectory, const std::string& frame_id,
                 const ros::Time& start_time);

/// The core trajectory of a message, its clock relative to msg.start_time. A message without
/// segments gives an empty trajectory.
/// \throws std::invalid_argument when the array sizes disagree (n + 1 knots, 4 n coefficients
///         per axis), the first knot is not 0, the knots do not increase or a value is not finite
SplineTrajectory fromMsg(const Trajectory& msg);

}  // namespace diff_drive_nav
