// rostest: the controller node alone, the test playing localisation and odometry (tf map -> odom
// -> base_link) and watching /cmd_vel and ~state: no pose or a stale pose -> zero command; a
// fresh pose -> it drives, a late localisation does not make it late; a malformed /trajectory
// stops the robot and the node keeps working; a task whose command loses its last subscriber
// ends. Bounded waits.
// The test drives /clock (use_sim_time) in lockstep with the controller's ~tick and publishes
// the pose on that clock's thread, so that the pose's age at each control tick, which decides
// between "fresh" and "stale", does not depend on how the machine schedules the test.
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Twist.h>
#include <gtest/gtest.h>

#include <ros/ros.h>
#include <tf2_ros/transform_broadcaster.h>
#include "lockstep_clock.h"
#include "wait_for.h"

#include <atomic>
#include <cmath>
#include <functional>
#include <memory>
#include <string>

#include "diff_drive_nav/ControllerState.h"
#include "diff_drive_nav/Trajectory.h"
#include "diff_drive_nav/ros/conversions.h"

namespace diff_drive_nav
{
namespace
{
constexpr double kWaitSeconds = 10.0;  // [s] wall time
constexpr int kPoseSteps = 4;          // the test's localisation: every 4 clock steps of 5 ms

class ControllerPose : public ::testing::Test
{
protected:
  void SetUp() override
  {
    subscribeCommands();
    state_subscriber_ = nh_.subscribe("controller/state", 10, &ControllerPose::onState, this);
    goal_publisher_ = nh_.advertise<geometry_msgs::PoseStamped>("controller/goal", 1);
    trajectory_publisher_ = nh_.advertise<Trajectory>("trajectory", 1);
    LockstepClockParams clock;
    clock.start = clock_time_;
    clock_ = std::make_unique<LockstepClock>(clock,
                                             [this](const ros::Time& now)
                                             {
                                               if (publish_pose_ && ++steps_ % kPoseSteps == 0)
                                                 broadcastPose(now);
                                             });
    ASSERT_TRUE(waitFor(
        [this]
        {
          return goal_publisher_.getNumSubscribers() > 0 &&
                 trajectory_publisher_.getNumSubscribers() > 0 &&
                 cmd_subscriber_.getNumPublishers() > 0;
        },
        kWaitSeconds))
        << "the controller is not up";
  }

  void TearDown() override { clock_time_ = clock_->time(); }

  bool waitFor(const std::function<bool()>& condition, double timeout)
  {
    return spinUntil(condition, timeout);
  }

  /// The REP 105 chain: map -> odom (the localisation, stamped correction_delay_ late) and
  /// odom -> base_link (the odometry: at x = odometry_speed_ * t on the clock).
  void broadcastPose(const ros::Time& stamp)
  {
    geometry_msgs::TransformStamped correction;
    correction.header.stamp = stamp - ros::Duration(correction_delay_);
    correction.header.frame_id = "map";
    correction.child_frame_id = "odom";
    correction.transform = toTransformMsg({kCorrectionX, 0.0, 0.0});
    geometry_msgs::TransformStamped odometry;
    odometry.header.stamp = stamp;
    odometry.header.frame_id = "odom";
    odometry.child_frame_id = "base_link";
    odometry.transform = toTransformMsg({odometry_speed_ * stamp.toSec(), 0.0, 0.0});
    broadcaster_.sendTransform({correction, odometry});
  }

  void subscribeCommands()
  {
    cmd_subscriber_ = nh_.subscribe("cmd_vel", 10, &ControllerPose::onCommand, this);
  }

  void onCommand(const geometry_msgs::Twist& msg)
  {
    command_ = msg;
    ++command_count_;
  }
  void onState(const ControllerState& msg) { state_ = msg; }

  void sendGoal(double x)
  {
    geometry_msgs::PoseStamped goal;
    goal.header.frame_id = "map";
    goal.header.stamp = ros::Time::now();
    goal.pose = toPoseMsg({x, 0.0, 0.0});
    goal_publisher_.publish(goal);
  }

  /// Waits for commands after the current one, all of them zero, with ~state "no_pose".
  void expectStoppedForLackOfPose()
  {
    ASSERT_TRUE(waitFor([this] { return state_.phase == "no_pose"; }, kWaitSeconds))
        << "phase " << state_.phase;
    const int first = command_count_;
    ASSERT_TRUE(waitFor([&] { return command_count_ >= first + 5; }, kWaitSeconds));
    EXPECT_EQ(command_.linear.x, 0.0);
    EXPECT_EQ(command_.angular.z, 0.0);
  }

  ros::NodeHandle nh_;
  tf2_ros::TransformBroadcaster broadcaster_;
  ros::Subscriber cmd_subscriber_;
  ros::Subscriber state_subscriber_;
  ros::Publisher goal_publisher_;
  ros::Publisher trajectory_publisher_;
  static constexpr double kCorrectionX = 0.2;  ///< map -> odom [m]
  std::atomic<bool> publish_pose_{false};      ///< Read on the clock's thread
  std::atomic<double> correction_delay_{0.0};  ///< [s], read on the clock's thread
  std::atomic<double> odometry_speed_{0.0};    ///< [m/s], read on the clock's thread
  int steps_ = 0;                              ///< Clock steps (the clock's thread only)
  std::unique_ptr<LockstepClock> clock_;       ///< Last: its thread stops before the rest goes
  static double clock_time_;                   ///< Where the next test's clock starts [s]
  geometry_msgs::Twist command_;
  int command_count_ = 0;
  ControllerState state_;
};

double ControllerPose::clock_time_ = 1.0;

TEST_F(ControllerPose, MissingStaleAndFreshPose)
{
  // No tf at all: a goal gives zero commands, not a guess.
  sendGoal(1.0);
  expectStoppedForLackOfPose();

  // Localisation comes up: it drives towards the goal ahead.
  publish_pose_ = true;
  ASSERT_TRUE(waitFor([this] { return command_.linear.x > 0.05; }, kWaitSeconds))
      << "no forward command with a fresh pose";
  EXPECT_EQ(state_.phase, "approach");

  // Localisation freezes: after pose_timeout (0.5 s) the commands are zero again.
  publish_pose_ = false;
  expectStoppedForLackOfPose();

  // And it resumes the same goal when the pose returns.
  publish_pose_ = true;
  ASSERT_TRUE(waitFor([this] { return command_.linear.x > 0.0; }, kWaitSeconds));
}

TEST_F(ControllerPose, ALateLocalizerDoesNotMakeThePoseLate)
{
  // The localisation 0.3 s late (within pose_timeout), the odometry fresh and moving at
  // 0.25 m/s: the pose is the latest map -> odom times the latest odometry, not the two at
  // their latest common time, which would put the robot 7.5 cm back.
  correction_delay_ = 0.3;
  odometry_speed_ = 0.25;
  publish_pose_ = true;
  const double goal_x = clock_->time() * 0.25 + 5.0;
  sendGoal(goal_x);
  ASSERT_TRUE(waitFor([this] { return state_.phase == "approach"; }, kWaitSeconds))
      << "phase " << state_.phase;
  const ros::Time first = state_.header.stamp;
  ASSERT_TRUE(
      waitFor([&] { return state_.header.stamp > first + ros::Duration(0.5); }, kWaitSeconds));
  const ControllerState sample = state_;
  // The odometry the cycle saw is at most one pose period (4 clock steps of 5 ms) old.
  const double robot_x = kCorrectionX + 0.25 * sample.header.stamp.toSec();
  EXPECT_NEAR(sample.rho, goal_x - robot_x, 0.25 * 0.02 + 1e-3);
  // The localisation beyond pose_timeout, the odometry still fresh: no pose.
  correction_delay_ = 0.8;
  expectStoppedForLackOfPose();
  correction_delay_ = 0.0;
  odometry_speed_ = 0.0;
}

TEST_F(ControllerPose, MalformedTrajectoryStopsTheRobotAndTheNodeCarriesOn)
{
  publish_pose_ = true;
  sendGoal(2.0);
  ASSERT_TRUE(waitFor([this] { return command_.linear.x > 0.05; }, kWaitSeconds));
  Trajectory bad;
  bad.header.frame_id = "map";
  bad.start_time = ros::Time::now();
  bad.knot_times = {0.0, 1.0, 2.0};
  bad.x_coefficients = {0.0, 0.0, 1.0, 0.0};  // 4 entries, two segments need 8
  bad.y_coefficients = {0.0, 0.0, 0.0, 0.0};
  trajectory_publisher_.publish(bad);
  ASSERT_TRUE(waitFor([this] { return state_.phase == "idle"; }, kWaitSeconds));
  EXPECT_EQ(command_.linear.x, 0.0);
  EXPECT_EQ(command_.angular.z, 0.0);
  // Still alive: a new goal drives again.
  sendGoal(2.0);
  ASSERT_TRUE(waitFor([this] { return command_.linear.x > 0.05; }, kWaitSeconds));
}

TEST_F(ControllerPose, ATaskEndsWhenItsCommandLosesItsLastSubscriber)
{
  // A restarted cmd_mux or driver would otherwise pass on the command of a task that ran on
  // while nothing took it.
  publish_pose_ = true;
  sendGoal(2.0);
  ASSERT_TRUE(waitFor([this] { return command_.linear.x > 0.05; }, kWaitSeconds));
  cmd_subscriber_.shutdown();  // the only subscriber of /cmd_vel: the command's taker dies
  ASSERT_TRUE(waitFor([this] { return state_.phase == "idle"; }, kWaitSeconds))
      << "phase " << state_.phase << ": the task went on without a taker of its command";
  // A taker comes back: the dropped task stays dropped, nothing but zeros reaches it.
  command_ = geometry_msgs::Twist();
  const int first = command_count_;
  subscribeCommands();
  const double resubscribed = clock_->time();
  ASSERT_TRUE(waitFor([&] { return clock_->time() > resubscribed + 1.0; }, kWaitSeconds));
  EXPECT_EQ(state_.phase, "idle");
  EXPECT_EQ(command_count_, first) << "commands of the dropped task after it ended";
  EXPECT_EQ(command_.linear.x, 0.0);
  EXPECT_EQ(command_.angular.z, 0.0);
  // And a new goal drives again.
  sendGoal(2.0);
  ASSERT_TRUE(waitFor([this] { return command_.linear.x > 0.05; }, kWaitSeconds));
}

}  // namespace
}  // namespace diff_drive_nav

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_controller_pose");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
