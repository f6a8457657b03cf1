/// \file
/// How the nodes log: each node file names its logger once,
///     constexpr char kLogName[] = "controller";   // the node's default name
/// and logs through it, so rosconsole can set the level of one node (logger
/// ros.diff_drive_nav.<name>); every message starts with the node's resolved name,
///     ROS_INFO_NAMED(kLogName, "%s: goal reached", nodeName());   // "/controller: goal reached"
/// (no name is written by hand: docs/developing.md says why); a message repeated while a
/// condition lasts is throttled with one of the periods below,
/// ROS_WARN_THROTTLE_NAMED(kWarningPeriod, kLogName, ...).
#pragma once

#include <ros/this_node.h>

namespace diff_drive_nav
{
/// The prefix of every log message: the name the node runs under ("/controller", or
/// "/unstable_controller" when started with __name:=unstable_controller).
inline const char* nodeName()
{
  return ros::this_node::getName().c_str();
}

/// Seconds between repeats of a message that may come at every message or cycle (a non-finite
/// command dropped, a refused plan, a command timeout while moving).
constexpr double kBadInputLogPeriod = 1.0;

/// Seconds between repeats of the same warning while a condition lasts (no pose, no transform).
constexpr double kWarningPeriod = 2.0;

/// Seconds between repeats of a warning about a condition that may last long or recur often
/// (no encoder data yet, the simulator skipping simulated time after a stall).
constexpr double kSlowWarningPeriod = 5.0;

}  // namespace diff_drive_nav
