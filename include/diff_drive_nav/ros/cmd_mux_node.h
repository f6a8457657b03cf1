/// \file
/// The cmd_mux node (SPEC §5, teleoperation): sits in front of the motor driver and lets a
/// person override the autonomy. Inputs teleop/cmd_vel (priority) and controller/cmd_vel, output
/// cmd_vel (all geometry_msgs/Twist, relative names for <remap>); the source in charge is
/// published latched on ~active_source ("teleop", "autonomy" or "none").
#pragma once

#include <geometry_msgs/Twist.h>
#include <ros/ros.h>

#include "diff_drive_nav/core/command_mux.h"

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

  /// Periodic re-evaluation: a silent source loses control on time.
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
  ros::Timer tick_timer_;
};

}  // namespace diff_drive_nav
