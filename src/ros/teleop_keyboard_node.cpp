#include "diff_drive_nav/ros/teleop_keyboard_node.h"

#include <geometry_msgs/Twist.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <optional>
#include <stdexcept>
#include <string>

#include "diff_drive_nav/ros/conversions.h"
#include "diff_drive_nav/ros/parameters.h"

namespace diff_drive_nav
{
namespace
{
/// How often the terminal is read [s]: short enough that a key acts at once, independent of
/// the (slower) repeat rate.
constexpr double kKeyPollPeriod = 0.02;

/// How long the final zero is given to reach the subscribers before the node shuts down [s]:
/// roscpp writes messages from its own thread, and a shutdown right after publish() can drop
/// the message.
constexpr double kFinalCommandLinger = 0.3;

constexpr const char* kHelp =
    "teleop_keyboard: drive the robot from this terminal\n"
    "  w / arrow up     forward          s / arrow down    backward\n"
    "  a / arrow left   turn left        d / arrow right   turn right\n"
    "  q or +           faster           z or -            slower\n"
    "  space            stop             x or ctrl-c       stop and quit\n";

TeleopKeyboardParams loadTeleopKeyboardParams(const ros::NodeHandle& private_nh)
{
  TeleopKeyboardParams params;
  private_nh.param("linear_speed", params.linear_speed, params.linear_speed);
  private_nh.param("angular_speed", params.angular_speed, params.angular_speed);
  private_nh.param("linear_step", params.linear_step, params.linear_step);
  private_nh.param("angular_step", params.angular_step, params.angular_step);
  private_nh.param("rate", params.rate, params.rate);
  private_nh.param("key_timeout", params.key_timeout, params.key_timeout);
  params.validate();
  return params;
}

}  // namespace

TeleopKeyboardNode::TeleopKeyboardNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh)
{
  try
  {
    // First, so that without a terminal nothing is advertised; a later throw restores it.
    terminal_ = std::make_unique<RawTerminal>(STDIN_FILENO);
  }
  catch (const std::runtime_error& error)
  {
    throw std::runtime_error(std::string("standard input: ") + error.what() +
                             ". teleop_keyboard reads keys from a terminal: run it in one "
                             "(rosrun diff_drive_nav teleop_keyboard; over ssh, ssh -t), or "
                             "from a launch file started in a terminal, with output=\"screen\"");
  }

  const RobotParams robot = loadRobotParams(nh, private_nh);
  const TeleopKeyboardParams params = loadTeleopKeyboardParams(private_nh);
  teleop_ = std::make_unique<KeyboardTeleop>(params, robot);
  ROS_INFO(
      "teleop_keyboard: linear_speed=%.3f m/s, angular_speed=%.3f rad/s, linear_step=%.3f m/s, "
      "angular_step=%.3f rad/s, rate=%.1f Hz, key_timeout=%.2f s, limits %.3f m/s and %.3f rad/s",
      params.linear_speed, params.angular_speed, params.linear_step, params.angular_step,
      params.rate, params.key_timeout, robot.max_linear_speed, robot.max_angular_speed);

  command_publisher_ = nh.advertise<geometry_msgs::Twist>("teleop/cmd_vel", 1);
  std::fputs(kHelp, stdout);
  printStatus();

  key_timer_ =
      nh.createWallTimer(ros::WallDuration(kKeyPollPeriod), &TeleopKeyboardNode::pollKeys, this);
  repeat_timer_ =
      nh.createTimer(ros::Duration(1.0 / params.rate), &TeleopKeyboardNode::repeatCommand, this);
}

TeleopKeyboardNode::~TeleopKeyboardNode()
{
  terminal_.reset();
  std::fputs("\n", stdout);
  std::fflush(stdout);
}

void TeleopKeyboardNode::pollKeys(const ros::WallTimerEvent& /*event*/)
{
  if (quitting_)
    return;
  if (const int signal = RawTerminal::terminationSignal())
  {
    quit(signal == SIGHUP ? "the terminal hung up" : "signal received");
    return;
  }
  // Key times are wall time: they measure a person, whatever the simulation's clock does.
  const double now = ros::WallTime::now().toSec();
  for (const char byte : terminal_->readAvailable())
  {
    const std::optional<TeleopKey> key = decoder_.decode(byte);
    if (!key)
      continue;
    if (teleop_->press(*key, now))
      publishCommand();
    if (teleop_->quitRequested())
    {
      quit("quit key");
      return;
    }
    printStatus();
  }
  if (teleop_->stopIfIdle(now))
  {
    publishCommand();
    printStatus();
  }
}

void TeleopKeyboardNode::repeatCommand(const ros::TimerEvent& /*event*/)
{
  if (!quitting_ && teleop_->moving())
    publishCommand();
}

void TeleopKeyboardNode::publishCommand()
{
  command_publisher_.publish(toTwistMsg(teleop_->command()));
}

void TeleopKeyboardNode::quit(const char* reason)
{
  quitting_ = true;
  command_publisher_.publish(geometry_msgs::Twist());
  ros::WallDuration(kFinalCommandLinger).sleep();
  std::printf("\nteleop_keyboard: %s, robot stopped\n", reason);
  ros::shutdown();
}

void TeleopKeyboardNode::printStatus() const
{
  const Twist2D command = teleop_->command();
  // \r and erase-line keep the status on one line, rewritten after each key.
  std::printf(
      "\r\x1b[Kspeed levels %.2f m/s %.2f rad/s | command v = %+.2f m/s, omega = %+.2f "
      "rad/s",
      teleop_->linearSpeed(), teleop_->angularSpeed(), command.v, command.omega);
  std::fflush(stdout);
}

}  // namespace diff_drive_nav
