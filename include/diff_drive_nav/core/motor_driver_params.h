/// \file
/// The motor driver node's parameters (config/motor_driver.yaml) and their rules, ROS-free so
/// they are unit-tested without a roscore; the robot's come from robot.yaml.
#pragma once

#include <array>
#include <string>

#include "diff_drive_nav/core/motion_limits.h"
#include "diff_drive_nav/core/pi_controller.h"

namespace diff_drive_nav
{
/// Where the driver's motor commands go and its encoder data come from (~backend).
enum class MotorDriverBackend
{
  kSim,    ///< "sim": /wheel_cmd out, /wheel_states in (the simulator)
  kSerial  ///< "serial": a motor board on a serial port
};

/// "sim" or "serial".
std::string toString(MotorDriverBackend backend);

/// The inverse of toString(MotorDriverBackend).
/// \throws std::invalid_argument("backend = '<name>': must be one of sim, serial")
MotorDriverBackend parseMotorDriverBackend(const std::string& name);

/// The driver's parameters (config/motor_driver.yaml); the robot's come from robot.yaml.
struct MotorDriverParams
{
  MotorDriverBackend backend = MotorDriverBackend::kSim;  ///< ~backend
  double rate = 100.0;                                    ///< Control loop rate [Hz], > 0
  double cmd_timeout = 0.5;         ///< No cmd_vel for this long -> stop [s], > 0
  double encoder_timeout = 0.25;    ///< No encoder data for this long -> motors to zero [s], > 0
  PiParams pi;                      ///< ~kp, ~ki, ~max_voltage (output limit), ~feed_forward
  AccelerationLimits acceleration;  ///< ~max_linear_acceleration, ~max_angular_acceleration
  std::string odom_frame = "odom";
  std::string base_frame = "base_link";
  std::string right_joint = "right_wheel_joint";
  std::string left_joint = "left_wheel_joint";
  bool publish_tf = true;  ///< Broadcast odom -> base_link
  std::array<double, 6> pose_covariance{{1e-3, 1e-3, 1e6, 1e6, 1e6, 1e-2}};   ///< Diagonal
  std::array<double, 6> twist_covariance{{1e-3, 1e-3, 1e6, 1e6, 1e6, 1e-2}};  ///< Diagonal
  // Serial backend
  std::string port = "/dev/ttyUSB0";  ///< Serial device of the motor board
  int baud = 115200;                  ///< Line speed [bit/s], > 0
  int ticks_per_revolution = 4096;    ///< Encoder ticks per wheel revolution (board's count), > 0
  double reconnect_period = 1.0;      ///< Retry period while the port is gone [s], > 0

  bool serial() const { return backend == MotorDriverBackend::kSerial; }
  /// Throws std::invalid_argument naming the first parameter that breaks its rule.
  void validate() const;
};

}  // namespace diff_drive_nav
