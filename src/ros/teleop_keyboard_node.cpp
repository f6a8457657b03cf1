#include "diff_drive_nav/ros/teleop_keyboard_node.h"

#include <geometry_msgs/Twist.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <optional>
#include <stdexcept>
#include <string>

#include "diff_drive_nav/ros/conversions.h"
#include "diff_drive_nav/ros/logging.h"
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

constexpr char kLogName[] = "teleop_keyboard";

/// Reads the robot's limits and the node's parameters into params, validates and logs them.
RobotParams loadTeleopKeyboardParams(const ros::NodeHandle& nh, const ros::NodeHandle& private_nh,
                                     TeleopKeyboardParams& params)
{
  ParameterReader reader(nh, private_nh);
  const RobotParams robot = reader.robot();
  reader.read("linear_speed", params.linear_speed, "m/s");
  reader.read("angular_speed", params.angular_speed, "rad/s");
  reader.read("linear_step", params.linear_step, "m/s");
  reader.read("angular_step", params.angular_step, "rad/s");
  reader.read("rate", params.rate, "Hz");
  reader.read("key_timeout", params.key_timeout, "s");
  params.validate();
  reader.log(kLogName);
  return robot;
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

  TeleopKeyboardParams params;
  const RobotParams robot = loadTeleopKeyboardParams(nh, private_nh, params);
  teleop_ = std::make_unique<KeyboardTeleop>(params, robot);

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
