/// \file
/// The freshness rule for timed motion commands (plans, trajectories), ROS-free.
///
/// Latched topics outlive the nodes that consume them: a restarted trajectory_generator or
/// controller is handed the last /plan or /trajectory again, possibly long executed. Nothing
/// else survives the restart, so the rule that keeps such a replay from moving the robot is one
/// of time alone: a plan or trajectory is only acted on while its time is current, that is set
/// and within max_age of now (either way: a stamp far in the future is as wrong as an old one).
/// A command older than that has either been executed or was meant for a situation that has
/// passed; a new goal always brings a new one.
#pragma once

#include <string>

namespace diff_drive_nav
{
/// Why a timed command is not current, or "" when it is.
/// \param stamp    Its time [s]; 0 means unset
/// \param now      The current time, same clock [s]
/// \param max_age  Largest |now - stamp| accepted [s], > 0
std::string stalenessError(double stamp, double now, double max_age);

/// Why a timed command is a replay from before the receiver started, or "" when it is not.
/// The freshness rule above leaves a window: a node restarted within max_age of the last
/// command is handed it again by the latch while it still counts as current. A command made
/// before the node was started (subscribed) cannot be meant for it: the sender makes a new one
/// for every goal (and move_base sends a plan again when no trajectory follows it).
/// \param stamp    Its time [s]
/// \param started  When the receiver started, same clock [s]; 0 (unknown): no check
std::string predatesError(double stamp, double started);

}  // namespace diff_drive_nav
