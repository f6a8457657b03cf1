/// \file
/// The teleop_keyboard node (SPEC §5, teleoperation): a person drives the robot from a terminal
/// (local or over ssh). It publishes geometry_msgs/Twist on teleop/cmd_vel, which cmd_mux
/// gives priority over the controller.
#pragma once

#include <ros/ros.h>

#include <memory>

#include "diff_drive_nav/core/teleop_keys.h"
#include "diff_drive_nav/io/raw_terminal.h"

namespace diff_drive_nav
{
class TeleopKeyboardNode
{
public:
  /// Switches standard input to raw mode before anything else, reads the robot limits
  /// (config/robot.yaml) and ~linear_speed, ~angular_speed, ~linear_step, ~angular_step,
  /// ~rate, advertises teleop/cmd_vel and prints the key help.
  /// \throws std::runtime_error when standard input is not a terminal
  /// \throws std::invalid_argument naming a parameter that breaks its rule
  TeleopKeyboardNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh);

  /// Restores the terminal (RawTerminal) and ends the status line.
  ~TeleopKeyboardNode();

private:
  /// Reads the keys typed since the last call and applies them; handles a quit request.
  void pollKeys(const ros::WallTimerEvent& event);

  /// Repeats a non-zero command, so that cmd_mux and the driver see a live stream. A zero is
  /// sent once, when the robot is stopped: the silence that follows hands control back to
  /// the autonomy after cmd_mux's ~teleop_timeout.
  void repeatCommand(const ros::TimerEvent& event);

  void publishCommand();

  /// Sends the zero, gives it time to leave, and shuts the node down.
  void quit(const char* reason);

  void printStatus() const;

  std::unique_ptr<RawTerminal> terminal_;
  KeyDecoder decoder_;
  std::unique_ptr<KeyboardTeleop> teleop_;
  ros::Publisher command_publisher_;
  ros::WallTimer key_timer_;
  ros::Timer repeat_timer_;
  bool quitting_ = false;
};

}  // namespace diff_drive_nav
