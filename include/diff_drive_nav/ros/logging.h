/// \file
/// How the nodes log: each node file names its logger once,
///     constexpr char kLogName[] = "controller";   // the node's default name
/// and logs through it, ROS_INFO_NAMED(kLogName, "controller: ..."), so rosconsole can set the
/// level of one node (logger ros.diff_drive_nav.<name>); a message repeated while a condition
/// lasts is throttled with one of the periods below, ROS_WARN_THROTTLE_NAMED(kWarningPeriod,
/// kLogName, ...).
#pragma once

namespace diff_drive_nav
{
/// Seconds between repeats of a message that may come at every message or cycle (a non-finite
/// command dropped, a refused plan, a command timeout while moving).
constexpr double kBadInputLogPeriod = 1.0;

/// Seconds between repeats of the same warning while a condition lasts (no pose, no transform).
constexpr double kWarningPeriod = 2.0;

/// Seconds between repeats of a warning about a condition that may last long or recur often
/// (no encoder data yet, the simulator skipping simulated time after a stall).
constexpr double kSlowWarningPeriod = 5.0;

}  // namespace diff_drive_nav
