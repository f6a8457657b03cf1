/// \file
/// A periodic ROS timer whose ticks fall on the grid k * period + offset of ROS time (simulated
/// time with use_sim_time), whenever the node was started: nextGridTick() in
/// core/lockstep_gate.h. With the simulator's lockstep gate holding the clock at each tick
/// until the node has answered it, every run sees the same ticks at the same simulated times.
#pragma once

#include <ros/ros.h>

#include <cmath>
#include <cstdint>
#include <functional>
#include <utility>

#include "diff_drive_nav/core/lockstep_gate.h"

namespace diff_drive_nav
{
class GridTimer
{
public:
  using Callback = std::function<void(const ros::TimerEvent&)>;

  GridTimer() = default;
  /// Calls callback at every k * period + offset [s] of ROS time; period > 0, offset in
  /// [0, period) (both rounded to nanoseconds).
  /// \throws std::invalid_argument from nextGridTick() for a bad period or offset
  GridTimer(ros::NodeHandle& nh, double period, double offset, Callback callback)
      : period_ns_(std::llround(period * 1e9)),
        offset_ns_(std::llround(offset * 1e9)),
        callback_(std::move(callback))
  {
    const ros::Duration first(toDuration(delayToNextTick()));
    timer_ = nh.createTimer(first, &GridTimer::onTimer, this);
  }
  GridTimer(const GridTimer&) = delete;
  GridTimer& operator=(const GridTimer&) = delete;

private:
  std::int64_t delayToNextTick() const
  {
    const std::int64_t now = static_cast<std::int64_t>(ros::Time::now().toNSec());
    return nextGridTick(now, period_ns_, offset_ns_) - now;
  }
  static ros::Duration toDuration(std::int64_t ns)
  {
    ros::Duration duration;
    duration.fromNSec(ns);
    return duration;
  }
  void onTimer(const ros::TimerEvent& event)
  {
    // Re-armed first, while the clock still reads this tick (the lockstep gate holds it until
    // the node answers): the next tick is the next grid time, not now + period (a late tick
    // would shift every later one).
    timer_.setPeriod(toDuration(delayToNextTick()), true);
    callback_(event);
  }

  std::int64_t period_ns_ = 0;
  std::int64_t offset_ns_ = 0;
  Callback callback_;
  ros::Timer timer_;
};

}  // namespace diff_drive_nav
