/// \file
/// The cmd_mux node (SPEC §5, teleoperation): sits in front of the motor driver and lets a
/// person override the autonomy. Inputs teleop/cmd_vel (priority) and controller/cmd_vel, output
/// cmd_vel (all geometry_msgs/Twist, relative names for <remap>); the source in charge is
/// published latched on ~active_source ("teleop", "autonomy" or "none"). ~tick
/// (std_msgs/Header) answers each re-evaluation with its stamp, for a clock in lockstep with the
/// node (test/lockstep_clock.h).
#pragma once

#include <geometry_msgs/Twist.h>
#include <ros/ros.h>

#include <memory>

#include "diff_drive_nav/core/command_mux.h"
#include "diff_drive_nav/ros/grid_timer.h"

namespace diff_drive_nav
{
class CmdMuxNode
{
public:
  /// Reads and validates ~teleop_timeout, ~autonomy_timeout and ~rate, then wires the topics
  /// and publishes "none" on ~active_source.
  /// \throws std::invalid_argument naming a parameter that breaks its rule
  CmdMuxNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh);

private:
  /// Non-finite commands are dropped (with a throttled warning) before the arbitration, so a
  /// broken source cannot keep control by publishing NaN.
  void onCommand(CommandSource source, const geometry_msgs::Twist::ConstPtr& command);

  /// Periodic re-evaluation: a silent source loses control on time; answered on ~tick.
  void onTick(const ros::TimerEvent& event);

  /// Publishes the source in charge when it changed, and a zero when nobody took over.
  void apply(const MuxDecision& decision);

  void publishActiveSource();

  CommandMuxParams params_;  // before mux_: it is built from them
  CommandMux mux_;
  ros::Subscriber teleop_subscriber_;
  ros::Subscriber autonomy_subscriber_;
  ros::Publisher command_publisher_;
  ros::Publisher active_source_publisher_;
  ros::Publisher tick_publisher_;
  std::unique_ptr<GridTimer> tick_timer_;  ///< On multiples of 1 / rate of ROS time
};

}  // namespace diff_drive_nav
