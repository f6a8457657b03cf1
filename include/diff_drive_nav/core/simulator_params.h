/// \file
/// The simulator node's parameters (config/simulator.yaml) and their rules, ROS-free so they
/// are unit-tested without a roscore; the robot's come from robot.yaml.
#pragma once

#include <string>
#include <vector>

#include "diff_drive_nav/core/diff_drive_simulation.h"
#include "diff_drive_nav/core/laser_scanner.h"
#include "diff_drive_nav/core/obstacles.h"
#include "diff_drive_nav/core/types.h"

namespace diff_drive_nav
{
/// What moves the simulated robot (~mode).
enum class SimulatorMode
{
  kMotors,  ///< "motors": /wheel_cmd drives the DC motor models (motor_driver needed)
  kIdeal,   ///< "ideal": /cmd_vel is integrated directly (no motors, no driver)
  /// "wheels": the wheels turn elsewhere (e.g. behind a motor board): their true angles on
  /// true_wheel_states move the robot, and the simulator stands in for the rest of the world
  /// (pose, map -> odom, /scan)
  kWheels
};

/// "motors", "ideal" or "wheels".
std::string toString(SimulatorMode mode);

/// The inverse of toString(SimulatorMode).
/// \throws std::invalid_argument("mode = '<name>': must be one of motors, ideal, wheels")
SimulatorMode parseSimulatorMode(const std::string& name);

/// The simulator's own parameters (config/simulator.yaml); the robot's come from robot.yaml.
struct SimulatorParams
{
  SimulatorMode mode = SimulatorMode::kMotors;  ///< ~mode
  Pose2D initial_pose;                          ///< ~x [m], ~y [m], ~theta [rad] in the map frame
  double physics_rate = 400.0;                  ///< Physics steps per simulated second [Hz], >= 200
  double wheel_state_rate = 200.0;              ///< /wheel_states rate [Hz], <= physics_rate
  double ground_truth_rate = 50.0;              ///< ~ground_truth and ~collision rate [Hz]
  double trail_rate = 2.0;                      ///< ~trail publishing rate [Hz]
  double trail_spacing = 0.02;                  ///< Distance between trail poses [m]
  int trail_max_poses = 4000;                   ///< Beyond this the older trail is decimated, >= 2
  double real_time_factor = 1.0;  ///< Simulated seconds per wall second (use_sim_time only)
  /// No /wheel_cmd for this long -> 0 V (the board's watchdog) [s]; the driver's encoder_timeout:
  /// with 0 V the motors coast to rest in about 0.45 s (motor_time_constant 0.1 s), so a dead
  /// driver's robot is at rest about 0.7 s after its last command, well within cmd_timeout + 0.5 s
  double wheel_cmd_timeout = 0.25;
  double cmd_timeout = 0.5;  ///< Ideal mode: no /cmd_vel for this long -> stop [s]
  /// Motors mode with use_sim_time: the clock runs at most this far ahead of the last
  /// /wheel_cmd's stamp (core/lockstep_gate.h) [s], >= 0; 0: no lockstep.
  /// 0.01: the motor driver's period (100 Hz), so that the clock stops at each of its ticks
  /// until it has answered it.
  double lockstep_lead = 0.01;
  /// The same for the controller's ~tick (the stamp of each of its ticks): at most this far
  /// ahead of its last stamp [s], >= 0; 0: the clock does not wait for it.
  /// 0.02: its period (50 Hz).
  double controller_lockstep_lead = 0.02;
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

  bool ideal() const { return mode == SimulatorMode::kIdeal; }
  bool wheels() const { return mode == SimulatorMode::kWheels; }
  /// Throws std::invalid_argument naming the first parameter that breaks its rule.
  void validate() const;
};

}  // namespace diff_drive_nav
