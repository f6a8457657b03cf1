/// \file
/// The simulator node: steps the simulated robot (DiffDriveSimulation) at a fixed physics rate
/// and stands in for the hardware and for localisation (CONTRACT.md, REP 105).
#pragma once

#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Header.h>
#include <tf2_ros/transform_broadcaster.h>
#include <visualization_msgs/MarkerArray.h>

#include <memory>
#include <string>
#include <vector>

#include "diff_drive_nav/WheelCmd.h"
#include "diff_drive_nav/core/command_watchdog.h"
#include "diff_drive_nav/core/diff_drive_simulation.h"
#include "diff_drive_nav/core/laser_scanner.h"
#include "diff_drive_nav/core/lockstep_gate.h"
#include "diff_drive_nav/core/pose_history.h"
#include "diff_drive_nav/core/simulator_params.h"
#include "diff_drive_nav/core/step_pacer.h"
#include "diff_drive_nav/core/wheel_turn_spread.h"

namespace diff_drive_nav
{
class SimulatorNode
{
public:
  /// Reads and validates the parameters, then starts the physics loop.
  /// \throws std::invalid_argument on a bad parameter
  SimulatorNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh);

private:
  void onWallTick(const ros::WallTimerEvent& event);
  void step();
  void publishWheelStates();
  void publishGroundTruth();
  void publishIdealOdometry();
  void publishMapToOdom(const ros::Time& stamp, const Pose2D& odom_pose);
  /// ~trail: the poses kept so far as a nav_msgs/Path in the map frame.
  void publishTrail();
  void onWheelCmd(const WheelCmd::ConstPtr& msg);
  /// Lockstep: the controller's ~tick, the stamp of each of its ticks.
  void onControllerTick(const std_msgs::Header::ConstPtr& msg);
  void onCmdVel(const geometry_msgs::Twist::ConstPtr& msg);
  void onTrueWheels(const sensor_msgs::JointState::ConstPtr& msg);
  void onMap(const nav_msgs::OccupancyGrid::ConstPtr& msg);
  void onOdom(const nav_msgs::Odometry::ConstPtr& msg);
  void onObstacleUpdates(const visualization_msgs::MarkerArray::ConstPtr& msg);
  void publishScan();
  void publishObstacles();
  /// The true pose at (or nearest to) a stamp, from the recent history.
  Pose2D truePoseAt(const ros::Time& stamp) const;

  SimulatorParams params_;
  std::unique_ptr<DiffDriveSimulation> simulation_;
  bool use_sim_time_ = false;
  double dt_ = 0.0;
  ros::Time time_;                    ///< Simulated time of the current state
  ros::Time time_start_;              ///< Simulated time of step 0
  std::unique_ptr<StepPacer> pacer_;  ///< Steps due against the wall clock

  /// Own /clock in motors mode: the clock waits for wheel_cmd (null: no lockstep).
  std::unique_ptr<LockstepGate> lockstep_;
  int lockstep_timeouts_ = 0;
  int controller_follower_ = -1;         ///< The controller's index in lockstep_
  ros::Subscriber controller_tick_sub_;  ///< Wall-clock fallbacks reported so far

  long long total_steps_ = 0;
  int wheel_state_every_ = 1;
  int ground_truth_every_ = 1;
  int trail_every_ = 1;
  int scan_every_ = 1;
  std::unique_ptr<LaserScanner> laser_;

  WheelVoltages voltages_;
  /// No /wheel_cmd for wheel_cmd_timeout: 0 V (times since step 0 [s])
  CommandWatchdog wheel_cmd_watchdog_{SimulatorParams().wheel_cmd_timeout};
  Twist2D cmd_vel_;
  /// Ideal mode: no /cmd_vel for cmd_timeout: stop (times since step 0 [s])
  CommandWatchdog cmd_vel_watchdog_{SimulatorParams().cmd_timeout};
  bool odom_received_ = false;
  std::unique_ptr<WheelTurnSpread> wheel_turns_;  ///< wheels mode: the true wheels' turn
  bool collision_reported_ = false;
  /// In contact at some physics step since the last ~collision message.
  bool contact_since_published_ = false;

  PoseHistory history_;               ///< True poses, for map -> odom at the odometry's stamp
  std::unique_ptr<PoseTrail> trail_;  ///< Where the robot went (~trail)

  ros::Publisher clock_pub_, wheel_states_pub_, ground_truth_pub_, collision_pub_, trail_pub_;
  ros::Publisher odom_pub_, joint_states_pub_;  // ideal mode: stands in for the driver
  ros::Publisher scan_pub_, obstacles_pub_;
  ros::Subscriber wheel_cmd_sub_, cmd_vel_sub_, map_sub_, odom_sub_, obstacle_updates_sub_;
  ros::Subscriber true_wheels_sub_;  // wheels mode
  tf2_ros::TransformBroadcaster tf_broadcaster_;
  ros::WallTimer timer_;
};

}  // namespace diff_drive_nav
