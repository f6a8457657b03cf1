/// \file
/// The motor driver node: cmd_vel -> wheel-speed PI loops -> motor commands through a backend
/// (simulator topics or a serial motor board), and wheel odometry from the encoders.
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <geometry_msgs/Twist.h>
#include <ros/ros.h>
#include <tf2_ros/transform_broadcaster.h>

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "diff_drive_nav/core/command_watchdog.h"
#include "diff_drive_nav/core/motor_backend.h"
#include "diff_drive_nav/core/motor_driver_params.h"
#include "diff_drive_nav/core/wheel_odometry.h"
#include "diff_drive_nav/core/wheel_speed_controller.h"
#include "diff_drive_nav/ros/grid_timer.h"
#include "diff_drive_nav/ros/parameters.h"

namespace diff_drive_nav
{
class MotorDriverNode
{
public:
  /// Reads and validates the parameters, opens the backend, starts the control loop.
  /// \throws std::invalid_argument on a bad parameter
  MotorDriverNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh);
  ~MotorDriverNode();

private:
  MotorDriverNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh, ParameterReader reader);

  void onCmdVel(const geometry_msgs::Twist::ConstPtr& msg);
  void onTimer(const ros::TimerEvent& event);
  void integrateSamples();
  void publishOdometry(const EncoderSample& sample);
  void stopMotors();
  /// /diagnostics: the verdict of core/driver_health.h on the period since the last report.
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& status);

  MotorDriverParams params_;
  RobotParams robot_;
  std::unique_ptr<MotorBackend> backend_;
  std::unique_ptr<WheelSpeedController> controller_;
  WheelOdometry odometry_;
  CommandWatchdog watchdog_;
  Twist2D command_;

  std::vector<EncoderSample> samples_;
  EncoderSample last_sample_;
  bool has_sample_ = false;
  double last_sample_received_ = 0.0;  ///< Driver clock when the last sample arrived [s]
  bool encoder_lost_ = false;
  double last_step_ = 0.0;

  ros::Subscriber cmd_vel_sub_;
  ros::Publisher odom_pub_, joint_states_pub_;
  tf2_ros::TransformBroadcaster tf_broadcaster_;
  std::unique_ptr<GridTimer> timer_;  ///< The PI loop, on multiples of its period

  // /diagnostics: what happened since the last report.
  diagnostic_updater::Updater diagnostics_;
  double last_report_ = 0.0;   ///< [s]
  double last_cmd_vel_ = 0.0;  ///< When the last cmd_vel arrived [s]
  int samples_since_report_ = 0;
  int steps_since_report_ = 0;
  int saturated_steps_ = 0;
  bool commanded_since_report_ = false;
  bool stopped_while_moving_ = false;  ///< The watchdog fired with a non-zero command
};

}  // namespace diff_drive_nav
