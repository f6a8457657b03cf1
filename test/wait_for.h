/// \file
/// The bounded waits of the rostests: poll a condition until it holds or a wall-clock timeout
/// passes, never a fixed sleep that hopes. Wall time, so a stalled /clock cannot stretch a wait.
#pragma once

#include <ros/ros.h>

#include <functional>
#include <mutex>

namespace diff_drive_nav
{
/// Polling period of the waits [s]: how often the condition is looked at, not a wait itself.
constexpr double kWaitPollPeriod = 0.005;

/// For tests whose callbacks run on this thread: spins (ros::spinOnce) and polls condition()
/// until it holds or timeout [s of wall time] passes. \return whether it held in time
inline bool spinUntil(const std::function<bool()>& condition, double timeout)
{
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(timeout);
  while (ros::ok() && ros::WallTime::now() < deadline)
  {
    ros::spinOnce();
    if (condition())
      return true;
    ros::WallDuration(kWaitPollPeriod).sleep();
  }
  return false;
}

/// For tests whose callbacks run on an AsyncSpinner and whose condition takes the locks it
/// needs itself (or reads what the callbacks write under no lock): polls condition() until it
/// holds or timeout [s of wall time] passes. \return whether it held in time
inline bool waitUntil(const std::function<bool()>& condition, double timeout)
{
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(timeout);
  while (ros::ok() && ros::WallTime::now() < deadline)
  {
    if (condition())
      return true;
    ros::WallDuration(kWaitPollPeriod).sleep();
  }
  return false;
}

/// For tests whose callbacks run on an AsyncSpinner: polls condition() with mutex held (the
/// one the callbacks take) until it holds or timeout [s of wall time] passes.
/// \return whether it held in time
inline bool pollUntil(std::mutex& mutex, const std::function<bool()>& condition, double timeout)
{
  return waitUntil(
      [&]
      {
        std::lock_guard<std::mutex> lock(mutex);
        return condition();
      },
      timeout);
}

}  // namespace diff_drive_nav
