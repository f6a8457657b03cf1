/// \file
/// The first valid ROS time at start-up. With /use_sim_time, ros::Time::now() reads 0 until
/// roscpp's own thread takes the first /clock: a node that judges messages by their age (a
/// latched /plan or /trajectory handed to a restarted node) or logs through throttled macros
/// (silent while the time is 0) waits for it before it subscribes.
#pragma once

#include <ros/ros.h>

#include "diff_drive_nav/ros/logging.h"

namespace diff_drive_nav
{
/// Longest wait for the first /clock at start-up [s of wall time].
constexpr double kFirstClockWait = 10.0;

/// Waits, at most kFirstClockWait of wall time, until ros::Time::now() is valid; on time-out
/// warns under log_name what the node does without it (`consequence`) and returns false.
inline bool waitForFirstClock(const char* log_name, const char* consequence)
{
  if (ros::Time::waitForValid(ros::WallDuration(kFirstClockWait)))
    return true;
  ROS_WARN_NAMED(log_name, "%s: no /clock within %.0f s: %s", nodeName(), kFirstClockWait,
                 consequence);
  return false;
}
}  // namespace diff_drive_nav
