/// \file
/// The controller node (CONTRACT.md): /trajectory or ~goal in, the pose from tf
/// map -> base_link, /cmd_vel and ~state out. All control logic is in core/motion_controller.h;
/// this class reads parameters, wires topics and guards against a missing or stale pose.
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <geometry_msgs/PoseStamped.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <std_msgs/Header.h>
#include <std_srvs/Empty.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <memory>
#include <string>
#include <vector>

#include "diff_drive_nav/Trajectory.h"
#include "diff_drive_nav/core/motion_controller.h"
#include "diff_drive_nav/core/navigation_goal.h"
#include "diff_drive_nav/core/obstacle_guard.h"
#include "diff_drive_nav/core/obstacle_scene.h"
#include "diff_drive_nav/ros/controller_reconfigure.h"
#include "diff_drive_nav/ros/grid_timer.h"

namespace diff_drive_nav
{
/// Everything the controller reads at start-up.
struct ControllerSettings
{
  ControllerNodeParams node;  ///< Rate, timeouts, frames
  ControllerParams control;   ///< Mode, gains, tolerances, limits (robot.yaml's speed limits)
  ObstacleGuardParams guard;  ///< The stop for unplanned obstacles
  double robot_radius = 0.0;  ///< From robot.yaml [m]
};

/// Reads the controller's parameters (ParameterReader: private names, defaults = the structs'
/// initialisers; the robot's through reader.robot()), validates them and logs them once.
/// \throws std::invalid_argument naming the parameter or gain condition that is broken
ControllerSettings loadControllerSettings(const ros::NodeHandle& nh,
                                          const ros::NodeHandle& private_nh);

class ControllerNode
{
public:
  /// \throws std::invalid_argument on an invalid parameter (the node then exits non-zero: it
  ///         never drives with unstable gains)
  ControllerNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh);

private:
  ControllerNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh,
                 const ControllerSettings& settings);

  void onTrajectory(const Trajectory& msg);
  void onGoal(const geometry_msgs::PoseStamped& msg);
  void onTimer(const ros::TimerEvent& event);
  void onScan(const sensor_msgs::LaserScan::ConstPtr& msg);
  /// Turns the pending scan into map-frame points once tf has the pose of its stamp.
  void placePendingScan();
  void onMap(const nav_msgs::OccupancyGrid& msg);

  /// Runs the obstacle guard on the latest scan and caps the reference speed (tracking only).
  void checkObstacles();
  /// Publishes a change of the guard's state on ~obstacle_state (and asks for a detour when it
  /// turns blocked).
  void reportGuardState();
  /// Blocked for longer than replan_timeout: publishes /map with the unexplained scan points
  /// marked (/obstacle_map), on which the planner replans its last goal from here.
  void requestDetour();

  /// ~brake (std_srvs/Empty): ends the task by braking to rest within the
  /// acceleration limits (phase "braking" on ~state), then idle. A new task ends the braking.
  bool onBrake(std_srvs::Empty::Request& request, std_srvs::Empty::Response& response);
  /// ~clear_obstacles (std_srvs/Empty): forgets the marked obstacles; /obstacle_map becomes
  /// the static /map again.
  bool onClearObstacles(std_srvs::Empty::Request& request, std_srvs::Empty::Response& response);
  /// One braking cycle: the last command ramped towards zero at the acceleration limits.
  void brakeStep();
  void publishObstacleLayer();

  /// Re-reads ~mode so it can be switched at run time between tasks; a bad name keeps the old.
  void refreshMode();
  /// map -> base_link from the latest map -> odom and the latest odom -> base_link.
  struct LatestPose
  {
    Pose2D pose;
    ros::Time stamp;      ///< The odometry's: the time the pose holds at
    double age = 0.0;     ///< Of the older of the two transforms [s]
    std::string problem;  ///< Why tf gave no pose; empty when it gave one
  };
  LatestPose latestPose() const;
  /// The pose, if both its transforms are no older than pose_timeout.
  bool lookUpPose(Pose2D& pose, ros::Time& stamp);
  /// Cancels the task and sends one zero command.
  /// True at the first tick after the last subscriber of cmd_vel went away (see the .cpp).
  bool commandTakerLeft();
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
  ros::Publisher tick_publisher_;  ///< ~tick: each tick's stamp (std_msgs/Header), for lockstep
  ros::Subscriber trajectory_subscriber_;
  ros::Subscriber goal_subscriber_;
  ros::Subscriber scan_subscriber_, map_subscriber_;
  ros::Publisher obstacle_state_publisher_, obstacle_map_publisher_;
  std::unique_ptr<GridTimer> timer_;  ///< The control loop, on its grid of ROS time
  bool active_ = false;  ///< Publishing commands (a task runs); a zero is sent when it ends
  /// cmd_vel had a subscriber at the last tick (commandTakerLeft)
  bool had_command_taker_ = false;
  ros::Time last_start_time_;  ///< start_time of the last /trajectory accepted (zero: none)
  /// When this node subscribed to /trajectory: an older trajectory was made for an earlier run
  /// of the controller (predatesError), however recent it is
  ros::Time started_;

  ObstacleGuard guard_;
  double robot_radius_ = 0.0;  ///< [m]
  ObstacleScene scene_;        ///< Latest scan, static map and obstacle layer
  ros::Time scan_stamp_;       ///< Stamp of the latest placed scan (zero: none yet)
  sensor_msgs::LaserScan::ConstPtr pending_scan_;  ///< Received, not yet placed
  GuardState reported_guard_state_ = GuardState::kClear;
  std_msgs::Header map_header_;  ///< Of /map: frame and stamp for /obstacle_map

  // Braking on request, progress on ~state, obstacles forgotten when gone.
  ros::ServiceServer brake_service_, clear_obstacles_service_;
  bool braking_ = false;         ///< ~brake: ramping the command down to rest
  Twist2D last_command_;         ///< The command last sent on cmd_vel
  ros::Time last_command_time_;  ///< When it was sent
  TrajectoryProgress progress_;  ///< Of the tracked trajectory
  ros::Time trajectory_stamp_;   ///< header.stamp of the task's /trajectory (zero: a ~goal)
  bool layer_dirty_ = false;     ///< The layer changed since it was last published
  ros::Time layer_published_;    ///< When /obstacle_map was last published
  std::unique_ptr<ControllerReconfigure> reconfigure_;  ///< Live tuning (dynamic_reconfigure)

  // /diagnostics: pose age, obstacle state and task (core/node_health.h).
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& status);
  diagnostic_updater::Updater diagnostics_;
  ros::Timer diagnostics_timer_;
  std::string last_phase_ = "idle";  ///< The last phase published on ~state
  std::string goal_text_;            ///< The task's goal, for /diagnostics
};

}  // namespace diff_drive_nav
