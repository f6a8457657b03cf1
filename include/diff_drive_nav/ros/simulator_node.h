/// \file
/// The simulator node: steps the simulated robot (DiffDriveSimulation) at a fixed physics rate
/// and stands in for the hardware and for localisation (CONTRACT.md, REP 105).
#pragma once

#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <tf2_ros/transform_broadcaster.h>
#include <visualization_msgs/MarkerArray.h>

#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "diff_drive_nav/WheelCmd.h"
#include "diff_drive_nav/core/diff_drive_simulation.h"
#include "diff_drive_nav/core/laser_scanner.h"
#include "diff_drive_nav/core/lockstep_gate.h"
#include "diff_drive_nav/core/step_pacer.h"

namespace diff_drive_nav
{
/// The simulator's own parameters (config/simulator.yaml); the robot's come from robot.yaml.
struct SimulatorParams
{
  /// "motors" (wheel_cmd -> DC motors), "ideal" (cmd_vel) or "wheels" (the wheels turn
  /// elsewhere, e.g. behind a motor board: their true angles on true_wheel_states move the
  /// robot, and the simulator stands in for the rest of the world: pose, map -> odom, /scan)
  std::string mode = "motors";
  Pose2D initial_pose;              ///< ~x [m], ~y [m], ~theta [rad] in the map frame
  double physics_rate = 400.0;      ///< Physics steps per simulated second [Hz], >= 200
  double wheel_state_rate = 200.0;  ///< /wheel_states rate [Hz], <= physics_rate
  double ground_truth_rate = 50.0;  ///< ~ground_truth and ~collision rate [Hz]
  double trail_rate = 2.0;          ///< ~trail publishing rate [Hz]
  double trail_spacing = 0.02;      ///< Distance between trail poses [m]
  int trail_max_poses = 20000;      ///< Oldest trail poses are dropped beyond this
  double real_time_factor = 1.0;    ///< Simulated seconds per wall second (use_sim_time only)
  double wheel_cmd_timeout =
      0.5;                   ///< No /wheel_cmd for this long -> 0 V (the board's watchdog) [s]
  double cmd_timeout = 0.5;  ///< Ideal mode: no /cmd_vel for this long -> stop [s]
  /// Motors mode with use_sim_time: the clock runs at most this far ahead of the last
  /// /wheel_cmd's stamp (core/lockstep_gate.h) [s], >= 0; 0: no lockstep.
  double lockstep_lead = 0.03;
  std::string map_frame = "map";
  std::string odom_frame = "odom";
  std::string base_frame = "base_link";
  SimulationParams simulation;  ///< Motors, encoders, noise, robot
  LaserScanParams laser;        ///< The simulated /scan (~laser_* parameters)
  /// Pose of laser_frame in base_frame (~laser_x [m], ~laser_y [m], ~laser_yaw [rad]); must
  /// equal the URDF's laser_joint, which places the frame for everyone else.
  Pose2D laser_mount{0.1, 0.0, 0.0};
  std::string laser_frame = "laser_link";
  std::vector<Obstacle> obstacles;  ///< ~obstacles: unplanned obstacles present from the start
  /// ~publish_map_to_odom: the simulator stands in for localisation (sim.launch
  /// localization:=truth); false when the localisation node publishes map -> odom.
  bool publish_map_to_odom = true;
  /// ~wheel_radius_error, ~wheel_separation_error: the simulated robot's wheel radius and
  /// separation are robot.yaml's times (1 + error), a calibration error the driver's odometry
  /// does not know of (relative, in (-0.5, 0.5)).
  double wheel_radius_error = 0.0;
  double wheel_separation_error = 0.0;

  bool ideal() const { return mode == "ideal"; }
  bool wheels() const { return mode == "wheels"; }
  /// Throws std::invalid_argument naming the first parameter that breaks its rule.
  void validate() const;
};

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
  void updateTrail();
  void onWheelCmd(const WheelCmd::ConstPtr& msg);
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
  int lockstep_timeouts_ = 0;  ///< Wall-clock fallbacks reported so far

  long long total_steps_ = 0;
  int wheel_state_every_ = 1;
  int ground_truth_every_ = 1;
  int trail_every_ = 1;
  int scan_every_ = 1;
  std::unique_ptr<LaserScanner> laser_;

  WheelVoltages voltages_;
  ros::Time last_wheel_cmd_;
  bool wheel_cmd_timed_out_ = true;
  Twist2D cmd_vel_;
  ros::Time last_cmd_vel_;
  bool had_cmd_vel_ = false;
  bool odom_received_ = false;
  // wheels mode: the last true wheel angles [rad] and the turn not yet applied to the pose [rad]
  bool true_wheels_received_ = false;
  WheelSpeeds true_wheel_angles_;
  WheelSpeeds pending_wheel_turn_;
  ros::Time true_wheels_stamp_;  ///< header stamp of the last true_wheel_states
  int spread_steps_ = 0;         ///< physics steps left to spread the pending turn over
  bool collision_reported_ = false;

  struct Stamped
  {
    ros::Time stamp;
    Pose2D pose;
  };
  std::deque<Stamped> history_;
  nav_msgs::Path trail_;

  ros::Publisher clock_pub_, wheel_states_pub_, ground_truth_pub_, collision_pub_, trail_pub_;
  ros::Publisher odom_pub_, joint_states_pub_;  // ideal mode: stands in for the driver
  ros::Publisher scan_pub_, obstacles_pub_;
  ros::Subscriber wheel_cmd_sub_, cmd_vel_sub_, map_sub_, odom_sub_, obstacle_updates_sub_;
  ros::Subscriber true_wheels_sub_;  // wheels mode
  tf2_ros::TransformBroadcaster tf_broadcaster_;
  ros::WallTimer timer_;
};

}  // namespace diff_drive_nav
