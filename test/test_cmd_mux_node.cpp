// rostest: cmd_mux forwards the controller until a teleop stream starts, then only teleop; the
// controller resumes after ~teleop_timeout of teleop silence; ~active_source follows; a
// non-finite command is dropped; when every source falls silent a zero is sent.
//
// On simulated time: the test drives /clock (use_sim_time in cmd_mux.test) in lockstep with
// cmd_mux's ~tick (test/lockstep_clock.h), and publishes both command streams on the clock's
// thread at their rates of simulated time. The clock stops at each of cmd_mux's ticks until it
// has answered it, so cmd_mux's clock is never more than one tick period (plus a clock step)
// behind the test's, however late the machine runs either; the timeout is measured on the
// test's clock with that lag as the margin.
#include <geometry_msgs/Twist.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <std_msgs/Header.h>
#include <std_msgs/String.h>

#include <atomic>
#include <cmath>
#include <functional>
#include <limits>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "lockstep_clock.h"
#include "wait_for.h"

namespace
{
constexpr double kWaitSeconds = 10.0;   ///< Bound of every wait for a condition [s, wall]
constexpr double kTeleopSpeed = 0.3;    ///< linear.x of the teleop stream [m/s]
constexpr double kAutonomySpeed = 0.1;  ///< linear.x of the controller stream [m/s]
constexpr double kTolerance = 1e-9;
constexpr double kClockStep = 0.005;  ///< [s, simulated]
constexpr int kAutonomySteps = 10;    ///< The controller stream: every 10 steps, 20 Hz [steps]
constexpr int kTeleopSteps = 20;      ///< The teleop stream: every 20 steps, 10 Hz [steps]
/// The clock waits this long for a tick of cmd_mux before it runs on without (a node that died)
/// [s, wall]: as long as every wait, so that the lockstep holds for the whole test.
constexpr double kClockWallTimeout = kWaitSeconds;

/// Polls a condition (the callbacks run on an AsyncSpinner) until it holds or kWaitSeconds pass.
bool waitFor(const std::function<bool()>& condition)
{
  return diff_drive_nav::waitUntil(condition, kWaitSeconds);
}

/// A constant Twist published every `steps` clock steps while running, from the clock's thread
/// (step()), so that the stream keeps its rate of simulated time however late the test runs.
class CommandStream
{
public:
  CommandStream(ros::NodeHandle& nh, const std::string& topic, double linear_x, int steps)
      : publisher_(nh.advertise<geometry_msgs::Twist>(topic, 10)), steps_(steps)
  {
    command_.linear.x = linear_x;
  }

  ros::Publisher& publisher() { return publisher_; }

  void start()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    running_ = true;
  }

  /// Stops the stream; returns the simulated time its last message was published at [s].
  double stop()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    running_ = false;
    return last_publish_;
  }

  /// Called on the clock's thread with each new time, before it is published on /clock.
  void step(const ros::Time& now, long step)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!running_ || step % steps_ != 0)
      return;
    publisher_.publish(command_);
    last_publish_ = now.toSec();
  }

private:
  ros::Publisher publisher_;
  int steps_;
  geometry_msgs::Twist command_;
  std::mutex mutex_;
  bool running_ = false;
  double last_publish_ = 0.0;
};

/// What arrives on cmd_vel and /cmd_mux/active_source.
class MuxOutput
{
public:
  /// \param clock  Simulated time of the test's clock [s]
  MuxOutput(ros::NodeHandle& nh, std::function<double()> clock) : clock_(std::move(clock))
  {
    command_subscriber_ = nh.subscribe("cmd_vel", 100, &MuxOutput::onCommand, this);
    source_subscriber_ = nh.subscribe("cmd_mux/active_source", 10, &MuxOutput::onSource, this);
  }

  struct Command
  {
    geometry_msgs::Twist twist;
    double received;  ///< The test's clock when it arrived [s, simulated]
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
    commands_.push_back({twist, clock_()});
  }
  void onSource(const std_msgs::String& source)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    sources_.push_back(source.data);
  }

  std::function<double()> clock_;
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
  const double tick_period = 1.0 / nh.param("cmd_mux/rate", 20.0);
  CommandStream autonomy(nh, "controller/cmd_vel", kAutonomySpeed, kAutonomySteps);
  CommandStream teleop(nh, "teleop/cmd_vel", kTeleopSpeed, kTeleopSteps);
  diff_drive_nav::LockstepClockParams clock_params;
  clock_params.tick_topic = "cmd_mux/tick";
  clock_params.tick_period = tick_period;
  clock_params.step = kClockStep;
  clock_params.wall_timeout = kClockWallTimeout;
  std::atomic<long> steps{0};
  diff_drive_nav::LockstepClock lockstep_clock(clock_params,
                                               [&](const ros::Time& now)
                                               {
                                                 const long step = ++steps;
                                                 autonomy.step(now, step);
                                                 teleop.step(now, step);
                                               });
  MuxOutput output(nh, [&] { return lockstep_clock.time(); });
  // Until cmd_mux's first tick the clock runs without waiting for it (test/lockstep_clock.h):
  // the streams start once it is in lockstep.
  std::atomic<bool> ticked{false};
  ros::Subscriber tick_subscriber = nh.subscribe<std_msgs::Header>(
      "cmd_mux/tick", 10, [&](const std_msgs::Header::ConstPtr&) { ticked = true; });
  // How far cmd_mux's clock may be behind the test's: the clock stops at each of its ticks.
  const double clock_lag = tick_period + kClockStep;
  ASSERT_TRUE(waitFor(
      [&]
      {
        return autonomy.publisher().getNumSubscribers() > 0 &&
               teleop.publisher().getNumSubscribers() > 0 &&
               output.commandSubscriber().getNumPublishers() > 0 && output.source() == "none" &&
               ticked;
      }))
      << "cmd_mux did not come up (latched active_source: '" << output.source() << "', "
      << (ticked ? "" : "no ") << "tick)";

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
  const double last_teleop = teleop.stop();
  ASSERT_TRUE(waitFor([&] { return output.countFrom(before_silence, kAutonomySpeed) >= 5; }));
  EXPECT_EQ(output.source(), "autonomy");
  {
    const std::vector<MuxOutput::Command> commands = output.commands();
    const std::size_t resumed = firstWithSpeed(commands, before_silence, kAutonomySpeed);
    ASSERT_LT(resumed, commands.size());
    // A lower bound only: delays can make the gap longer, never shorter than the timeout less
    // the lag of cmd_mux's clock behind the test's.
    EXPECT_GE(commands[resumed].received - last_teleop, teleop_timeout - clock_lag)
        << "the controller resumed after " << commands[resumed].received - last_teleop
        << " s of teleop silence (simulated)";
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
