// rostest: the move_base server with C++ actionlib::SimpleActionClient, on sim.launch (motors and
// PI loops, simulated time): a goal cancelled mid-way ends PREEMPTED with the robot braked to
// rest within the controller's deceleration limit and staying there (measured on the
// simulator's ground truth), and a new goal from a second client preempts the running one
// without the server braking in between. Every wait is bounded and waits for a condition.
#include <actionlib/client/simple_action_client.h>
#include <gtest/gtest.h>
#include <move_base_msgs/MoveBaseAction.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <mutex>
#include <string>

#include "diff_drive_nav/ControllerState.h"
#include "wait_for.h"

namespace diff_drive_nav
{
namespace
{
using Client = actionlib::SimpleActionClient<move_base_msgs::MoveBaseAction>;
using State = actionlib::SimpleClientGoalState;

constexpr double kStartupTimeout = 60.0;  // [s] wall
constexpr double kDriveTimeout = 120.0;   // [s] wall
constexpr double kUnderWaySpeed = 0.3;    // the robot is cruising above this [m/s]
// At rest: the end_to_end tests' thresholds [m/s, rad/s].
constexpr double kRestLinear = 0.005;
constexpr double kRestAngular = 0.01;
// The acceleration measured on the truth may exceed the command limit by the motor loops'
// overshoot and the finite difference's noise (the end_to_end tests' slack); a hard stop of the
// motors exceeds it several times.
constexpr double kAccelerationSlack = 1.5;
constexpr double kAccelerationWindow = 0.1;  // [s] of simulated time per speed difference
constexpr double kStillDistance = 0.005;     // [m] over kStillTime after rest
constexpr double kStillTime = 2.0;           // [s] simulated
constexpr double kXyTolerance = 0.02;        // the controller's default [m]

struct Sample
{
  double t, x, y, v, omega;
};

class MoveBaseActions : public ::testing::Test
{
protected:
  void SetUp() override
  {
    spinner_.start();
    truth_subscriber_ =
        nh_.subscribe("simulator/ground_truth", 100, &MoveBaseActions::onTruth, this);
    state_subscriber_ = nh_.subscribe("controller/state", 100, &MoveBaseActions::onState, this);
    plan_subscriber_ = nh_.subscribe("plan", 10, &MoveBaseActions::onPlan, this);
    map_subscriber_ = nh_.subscribe("prm_planner/inflated_map", 1, &MoveBaseActions::onMap, this);
    ASSERT_TRUE(pollUntil(
        mutex_, [this] { return !truth_.empty() && have_map_; }, kStartupTimeout))
        << "no ground truth or planner map";
    ASSERT_TRUE(client_.waitForServer(ros::Duration(kStartupTimeout))) << "no move_base server";
    max_linear_acceleration_ = nh_.param("controller/max_linear_acceleration", 1.0);
  }

  void onTruth(const nav_msgs::Odometry& msg)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    truth_.push_back({msg.header.stamp.toSec(), msg.pose.pose.position.x, msg.pose.pose.position.y,
                      msg.twist.twist.linear.x, msg.twist.twist.angular.z});
  }
  void onState(const ControllerState& msg)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    phases_.push_back(msg.phase);
  }
  void onPlan(const nav_msgs::Path& msg)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    last_plan_size_ = msg.poses.size();
    ++plan_count_;
  }
  void onMap(const nav_msgs::OccupancyGrid& /*msg*/)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    have_map_ = true;
  }

  static move_base_msgs::MoveBaseGoal goal(double x, double y, double yaw)
  {
    move_base_msgs::MoveBaseGoal g;
    g.target_pose.header.frame_id = "map";
    g.target_pose.header.stamp = ros::Time::now();
    g.target_pose.pose.position.x = x;
    g.target_pose.pose.position.y = y;
    g.target_pose.pose.orientation.z = std::sin(yaw / 2.0);
    g.target_pose.pose.orientation.w = std::cos(yaw / 2.0);
    return g;
  }

  bool atRest() const
  {
    return std::abs(truth_.back().v) < kRestLinear && std::abs(truth_.back().omega) < kRestAngular;
  }

  /// Largest |dv/dt| of the true speed over kAccelerationWindow differences from time t0 on.
  double peakAcceleration(double t0) const
  {
    double peak = 0.0;
    for (std::size_t i = 0, j = 0; i < truth_.size(); ++i)
    {
      if (truth_[i].t < t0)
        continue;
      j = std::max(j, i);
      while (j < truth_.size() && truth_[j].t - truth_[i].t < kAccelerationWindow)
        ++j;
      if (j == truth_.size())
        break;
      peak = std::max(peak, std::abs(truth_[j].v - truth_[i].v) / (truth_[j].t - truth_[i].t));
    }
    return peak;
  }

  ros::NodeHandle nh_;
  ros::AsyncSpinner spinner_{1};
  Client client_{"move_base", true};
  std::mutex mutex_;
  std::deque<Sample> truth_;
  std::deque<std::string> phases_;
  std::size_t last_plan_size_ = 0;
  int plan_count_ = 0;
  bool have_map_ = false;
  double max_linear_acceleration_ = 1.0;
  ros::Subscriber truth_subscriber_, state_subscriber_, plan_subscriber_, map_subscriber_;
};

TEST_F(MoveBaseActions, CancelMidWayBrakesToRestWithinTheDecelerationLimitAndStays)
{
  client_.sendGoal(goal(8.5, 2.5, 0.0));  // through the door to the east room
  ASSERT_TRUE(pollUntil(
      mutex_, [this] { return truth_.back().v > kUnderWaySpeed; }, kDriveTimeout))
      << "not under way";
  double cancelled_at = 0.0, speed_at_cancel = 0.0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    cancelled_at = truth_.back().t;
    speed_at_cancel = truth_.back().v;
    phases_.clear();
  }
  client_.cancelGoal();
  ASSERT_TRUE(client_.waitForResult(ros::Duration(30.0))) << "no result after the cancel";
  EXPECT_EQ(client_.getState(), State::PREEMPTED) << client_.getState().getText();
  ASSERT_TRUE(pollUntil(
      mutex_, [this] { return atRest(); }, 30.0))
      << "not at rest";
  std::lock_guard<std::mutex> lock(mutex_);
  // Braked along the limit, not stopped hard: the server used the controller's ~brake.
  EXPECT_NE(std::find(phases_.begin(), phases_.end(), "braking"), phases_.end());
  EXPECT_GT(speed_at_cancel, kUnderWaySpeed);
  EXPECT_LT(peakAcceleration(cancelled_at), kAccelerationSlack * max_linear_acceleration_)
      << "braked harder than max_linear_acceleration = " << max_linear_acceleration_;
  // The latched /plan is empty: a stale plan cannot drive the robot again.
  EXPECT_EQ(last_plan_size_, 0u);
  EXPECT_EQ(phases_.back(), "idle");
}

TEST_F(MoveBaseActions, RobotStaysAtRestAfterTheCancel)
{
  // (The previous test left the robot at rest after a cancel.)
  ASSERT_TRUE(pollUntil(
      mutex_, [this] { return atRest(); }, 30.0));
  double x0 = 0.0, y0 = 0.0, t0 = 0.0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    x0 = truth_.back().x;
    y0 = truth_.back().y;
    t0 = truth_.back().t;
  }
  double moved = 0.0;
  ASSERT_TRUE(pollUntil(
      mutex_,
      [&]
      {
        moved = std::max(moved, std::hypot(truth_.back().x - x0, truth_.back().y - y0));
        return truth_.back().t > t0 + kStillTime;
      },
      30.0));
  EXPECT_LT(moved, kStillDistance);
}

TEST_F(MoveBaseActions, ANewGoalFromAnotherClientPreemptsTheRunningOneWithoutBraking)
{
  Client second("move_base", true);
  ASSERT_TRUE(second.waitForServer(ros::Duration(kStartupTimeout)));
  client_.sendGoal(goal(8.5, 2.5, 0.0));
  ASSERT_TRUE(pollUntil(
      mutex_, [this] { return truth_.back().v > kUnderWaySpeed; }, kDriveTimeout))
      << "not under way";
  double preempted_at = 0.0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    preempted_at = truth_.back().t;
    phases_.clear();
  }
  second.sendGoal(goal(1.5, 1.5, 0.0));
  ASSERT_TRUE(client_.waitForResult(ros::Duration(30.0))) << "the first goal did not end";
  EXPECT_EQ(client_.getState(), State::PREEMPTED) << client_.getState().getText();
  ASSERT_TRUE(second.waitForResult(ros::Duration(kDriveTimeout))) << "the second goal did not end";
  EXPECT_EQ(second.getState(), State::SUCCEEDED) << second.getState().getText();
  std::lock_guard<std::mutex> lock(mutex_);
  EXPECT_LT(std::hypot(truth_.back().x - 1.5, truth_.back().y - 1.5), kXyTolerance);
  // No brake and no cancelled trajectory between the two goals.
  EXPECT_EQ(std::find(phases_.begin(), phases_.end(), "braking"), phases_.end());
  EXPECT_EQ(std::find(phases_.begin(), phases_.end(), "idle"), phases_.end());
  EXPECT_LT(peakAcceleration(preempted_at), kAccelerationSlack * max_linear_acceleration_);
}

}  // namespace
}  // namespace diff_drive_nav

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_move_base_actions");
  ros::NodeHandle nh;  // keeps the node alive across the tests
  return RUN_ALL_TESTS();
}
