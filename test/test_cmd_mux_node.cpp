// rostest: cmd_mux forwards the controller until a teleop stream starts, then only teleop; the
// controller resumes after ~teleop_timeout of teleop silence; ~active_source follows; a
// non-finite command is dropped; when every source falls silent a zero is sent.
#include <geometry_msgs/Twist.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <std_msgs/String.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "wait_for.h"

namespace
{
constexpr double kWaitSeconds = 10.0;   ///< Bound of every wait for a condition [s]
constexpr double kTeleopSpeed = 0.3;    ///< linear.x of the teleop stream [m/s]
constexpr double kAutonomySpeed = 0.1;  ///< linear.x of the controller stream [m/s]
constexpr double kTolerance = 1e-9;

/// Polls a condition (the callbacks run on an AsyncSpinner) until it holds or kWaitSeconds pass.
bool waitFor(const std::function<bool()>& condition)
{
  return diff_drive_nav::waitUntil(condition, kWaitSeconds);
}

/// Publishes a constant Twist at a rate on its own thread while running.
class CommandStream
{
public:
  CommandStream(ros::NodeHandle& nh, const std::string& topic, double linear_x, double rate)
      : publisher_(nh.advertise<geometry_msgs::Twist>(topic, 10)), period_(1.0 / rate)
  {
    command_.linear.x = linear_x;
  }
  ~CommandStream() { stop(); }

  ros::Publisher& publisher() { return publisher_; }

  void start()
  {
    running_ = true;
    thread_ = std::thread(
        [this]
        {
          while (running_ && ros::ok())
          {
            // Stamped before publish(): the mux cannot receive the message earlier than this.
            last_publish_ = ros::WallTime::now();
            publisher_.publish(command_);
            period_.sleep();
          }
        });
  }

  /// Stops the stream; returns the time just before its last message was published.
  ros::WallTime stop()
  {
    running_ = false;
    if (thread_.joinable())
      thread_.join();
    return last_publish_;
  }

private:
  ros::Publisher publisher_;
  ros::WallDuration period_;
  geometry_msgs::Twist command_;
  std::atomic<bool> running_{false};
  std::thread thread_;
  ros::WallTime last_publish_;
};

/// What arrives on cmd_vel and /cmd_mux/active_source.
class MuxOutput
{
public:
  explicit MuxOutput(ros::NodeHandle& nh)
  {
    command_subscriber_ = nh.subscribe("cmd_vel", 100, &MuxOutput::onCommand, this);
    source_subscriber_ = nh.subscribe("cmd_mux/active_source", 10, &MuxOutput::onSource, this);
  }

  struct Command
  {
    geometry_msgs::Twist twist;
    ros::WallTime received;
  };

  std::vector<Command> commands() const
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return commands_;
  }
  std::vector<std::string> sources() const
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return sources_;
  }
  std::string source() const
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return sources_.empty() ? "" : sources_.back();
  }
  /// Number of commands with linear.x == speed received from index `from` on.
  std::size_t countFrom(std::size_t from, double speed) const
  {
    std::lock_guard<std::mutex> lock(mutex_);
    std::size_t count = 0;
    for (std::size_t i = from; i < commands_.size(); ++i)
      count += std::abs(commands_[i].twist.linear.x - speed) < kTolerance ? 1 : 0;
    return count;
  }
  std::size_t size() const
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return commands_.size();
  }

  ros::Subscriber& commandSubscriber() { return command_subscriber_; }

private:
  void onCommand(const geometry_msgs::Twist& twist)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    commands_.push_back({twist, ros::WallTime::now()});
  }
  void onSource(const std_msgs::String& source)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    sources_.push_back(source.data);
  }

  mutable std::mutex mutex_;
  std::vector<Command> commands_;
  std::vector<std::string> sources_;
  ros::Subscriber command_subscriber_;
  ros::Subscriber source_subscriber_;
};

/// Index of the first command from `from` on with linear.x == speed, or size() if none.
std::size_t firstWithSpeed(const std::vector<MuxOutput::Command>& commands, std::size_t from,
                           double speed)
{
  for (std::size_t i = from; i < commands.size(); ++i)
    if (std::abs(commands[i].twist.linear.x - speed) < kTolerance)
      return i;
  return commands.size();
}

TEST(CmdMux, TeleopOverridesTheControllerAndTheControllerResumesAfterTheTimeout)
{
  ros::NodeHandle nh;
  const double teleop_timeout = ros::NodeHandle("~").param("teleop_timeout", 1.0);
  MuxOutput output(nh);
  CommandStream autonomy(nh, "controller/cmd_vel", kAutonomySpeed, 20.0);
  CommandStream teleop(nh, "teleop/cmd_vel", kTeleopSpeed, 10.0);
  ASSERT_TRUE(waitFor(
      [&]
      {
        return autonomy.publisher().getNumSubscribers() > 0 &&
               teleop.publisher().getNumSubscribers() > 0 &&
               output.commandSubscriber().getNumPublishers() > 0 && output.source() == "none";
      }))
      << "cmd_mux did not come up (latched active_source: '" << output.source() << "')";

  // The controller alone drives.
  autonomy.start();
  ASSERT_TRUE(waitFor([&] { return output.countFrom(0, kAutonomySpeed) >= 5; }));
  EXPECT_EQ(output.source(), "autonomy");

  // A non-finite teleop command is dropped: it neither reaches cmd_vel nor takes over, and the
  // controller keeps driving.
  geometry_msgs::Twist broken;
  broken.linear.x = std::numeric_limits<double>::quiet_NaN();
  teleop.publisher().publish(broken);
  const std::size_t after_broken = output.size();
  ASSERT_TRUE(waitFor([&] { return output.countFrom(after_broken, kAutonomySpeed) >= 10; }));
  for (const MuxOutput::Command& command : output.commands())
    EXPECT_TRUE(std::isfinite(command.twist.linear.x));
  EXPECT_EQ(output.source(), "autonomy");

  // Teleop takes over; from its first command on, no controller command passes.
  const std::size_t before_teleop = output.size();
  teleop.start();
  ASSERT_TRUE(waitFor([&] { return output.countFrom(before_teleop, kTeleopSpeed) >= 10; }));
  EXPECT_EQ(output.source(), "teleop");
  {
    const std::vector<MuxOutput::Command> commands = output.commands();
    const std::size_t first_teleop = firstWithSpeed(commands, before_teleop, kTeleopSpeed);
    for (std::size_t i = first_teleop; i < commands.size(); ++i)
      EXPECT_NEAR(commands[i].twist.linear.x, kTeleopSpeed, kTolerance) << "command " << i;
  }

  // Teleop falls silent: the controller resumes, and not before the timeout.
  const std::size_t before_silence = output.size();
  const ros::WallTime last_teleop = teleop.stop();
  ASSERT_TRUE(waitFor([&] { return output.countFrom(before_silence, kAutonomySpeed) >= 5; }));
  EXPECT_EQ(output.source(), "autonomy");
  {
    const std::vector<MuxOutput::Command> commands = output.commands();
    const std::size_t resumed = firstWithSpeed(commands, before_silence, kAutonomySpeed);
    ASSERT_LT(resumed, commands.size());
    // A lower bound only: delays can make the gap longer, never shorter.
    EXPECT_GE((commands[resumed].received - last_teleop).toSec(), teleop_timeout);
  }

  // Everyone falls silent: nobody is in charge and the robot gets one zero.
  const std::size_t before_stop = output.size();
  autonomy.stop();
  ASSERT_TRUE(waitFor([&] { return output.source() == "none"; }));
  ASSERT_TRUE(waitFor([&] { return output.countFrom(before_stop, 0.0) >= 1; }));

  const std::vector<std::string> expected{"none", "autonomy", "teleop", "autonomy", "none"};
  EXPECT_EQ(output.sources(), expected);
}

}  // namespace

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_cmd_mux_node");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const int result = RUN_ALL_TESTS();
  ros::shutdown();
  return result;
}
