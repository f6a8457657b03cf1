/// \file
/// The controller node (CONTRACT.md): /trajectory or ~goal in, the pose from tf
/// map -> base_link, /cmd_vel and ~state out. All control logic is in core/motion_controller.h;
/// this class reads parameters, wires topics and guards against a missing or stale pose.
#pragma once

#include <geometry_msgs/PoseStamped.h>
#include <ros/ros.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <string>

#include "diff_drive_nav/Trajectory.h"
#include "diff_drive_nav/core/motion_controller.h"

namespace diff_drive_nav
{
/// Reads the controller's parameters (private names, defaults = the structs' initialisers) and
/// the robot's speed limits (loadRobotParams), and validates them.
/// \throws std::invalid_argument naming the parameter or gain condition that is broken
ControllerParams loadControllerParams(const ros::NodeHandle& nh, const ros::NodeHandle& private_nh);

class ControllerNode
{
public:
  /// \throws std::invalid_argument on an invalid parameter (the node then exits non-zero: it
  ///         never drives with unstable gains)
  ControllerNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh);

private:
  void onTrajectory(const Trajectory& msg);
  void onGoal(const geometry_msgs::PoseStamped& msg);
  void onTimer(const ros::TimerEvent& event);

  /// Re-reads ~mode so it can be switched at run time between tasks; a bad name keeps the old.
  void refreshMode();
  /// The map -> base_link pose, if tf has one no older than pose_timeout.
  bool lookUpPose(Pose2D& pose);
  /// Cancels the task and sends one zero command.
  void stopRobot();
  void publishCommand(const Twist2D& command);
  void publishState(const ControllerOutput& output, const std::string& phase);

  ros::NodeHandle private_nh_;
  ControllerNodeParams node_params_;
  MotionController controller_;
  ControlMode task_mode_;  ///< The mode the running task was started with (for ~state)

  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  ros::Publisher cmd_vel_publisher_;
  ros::Publisher state_publisher_;
  ros::Subscriber trajectory_subscriber_;
  ros::Subscriber goal_subscriber_;
  ros::Timer timer_;
  bool active_ = false;  ///< Publishing commands (a task runs); a zero is sent when it ends
};

}  // namespace diff_drive_nav
