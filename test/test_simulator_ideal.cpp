// rostest: the simulator in ideal mode (sim.launch sim_mode:=ideal): the body follows /cmd_vel
// exactly, the initial pose comes from the launch arguments, the simulator's own /odom and tf
// agree with the truth, and a command stream that stops without a zero stops the robot.
#include <geometry_msgs/Twist.h>
#include <gtest/gtest.h>

#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <tf2_ros/transform_listener.h>
#include "drive_for.h"
#include "wait_for.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <mutex>

#include "diff_drive_nav/core/angles.h"
#include "diff_drive_nav/core/types.h"
#include "diff_drive_nav/ros/conversions.h"

namespace diff_drive_nav
{
namespace
{
constexpr double kWaitWall = 30.0;  // bounded waits [s of wall time]

class SimulatorIdealTest : public testing::Test
{
protected:
  void SetUp() override
  {
    cmd_pub_ = nh_.advertise<geometry_msgs::Twist>("cmd_vel", 10);
    truth_sub_ = nh_.subscribe<nav_msgs::Odometry>("simulator/ground_truth", 10,
                                                   [this](const nav_msgs::Odometry::ConstPtr& msg)
                                                   {
                                                     std::lock_guard<std::mutex> lock(mutex_);
                                                     truth_ = *msg;
                                                     ++truth_count_;
                                                   });
    odom_sub_ = nh_.subscribe<nav_msgs::Odometry>("odom", 10,
                                                  [this](const nav_msgs::Odometry::ConstPtr& msg)
                                                  {
                                                    std::lock_guard<std::mutex> lock(mutex_);
                                                    odom_ = *msg;
                                                  });
    ASSERT_TRUE(waitFor([this] { return truth_count_ > 0 && !odom_.header.stamp.isZero(); }));
  }

  bool waitFor(const std::function<bool()>& condition, double wall_seconds = kWaitWall)
  {
    return pollUntil(mutex_, condition, wall_seconds);
  }

  void drive(double v, double omega, double duration) { driveFor(cmd_pub_, v, omega, duration); }

  bool still() const
  {
    return truth_.twist.twist.linear.x == 0.0 && truth_.twist.twist.angular.z == 0.0;
  }

  Pose2D truth()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return toPose2D(truth_.pose.pose);
  }

  ros::NodeHandle nh_;
  ros::Publisher cmd_pub_;
  ros::Subscriber truth_sub_, odom_sub_;
  std::mutex mutex_;
  nav_msgs::Odometry truth_, odom_;
  int truth_count_ = 0;
};

TEST_F(SimulatorIdealTest, StartsAtTheLaunchPose)
{
  const Pose2D start = truth();
  EXPECT_NEAR(start.x, 2.0, 1e-9);
  EXPECT_NEAR(start.y, -1.0, 1e-9);
  EXPECT_NEAR(start.theta, 0.5, 1e-9);
}

TEST_F(SimulatorIdealTest, FollowsTheCommandExactlyAndStopsOnTimeout)
{
  const Pose2D start = truth();
  drive(0.3, 0.5, 3.0);  // then silence: the ideal mode's cmd_timeout stops it
  ASSERT_TRUE(waitFor([this] { return still(); }, 10.0));
  const Pose2D end = truth();
  // On an arc of radius v / omega = 0.6 m: the chord is 2 R sin(dtheta / 2).
  const double turn = angleDifference(end.theta, start.theta);
  ASSERT_GT(turn, 1.0);
  const double chord = std::hypot(end.x - start.x, end.y - start.y);
  EXPECT_NEAR(chord / (2.0 * std::sin(turn / 2.0)), 0.6, 1e-3);
  // The chord points along the mean heading.
  EXPECT_NEAR(
      angleDifference(std::atan2(end.y - start.y, end.x - start.x), start.theta + turn / 2.0), 0.0,
      1e-3);
}

TEST_F(SimulatorIdealTest, OdomAndTfAgreeWithTheTruth)
{
  drive(0.2, -0.4, 1.0);
  ASSERT_TRUE(waitFor([this] { return still(); }, 10.0));
  tf2_ros::Buffer buffer;
  tf2_ros::TransformListener listener(buffer);
  std::string error;
  ASSERT_TRUE(buffer.canTransform("map", "base_link", ros::Time(0), ros::Duration(5.0), &error))
      << error;
  const Pose2D through_tf =
      toPose2D(buffer.lookupTransform("map", "base_link", ros::Time(0)).transform);
  const Pose2D true_pose = truth();
  EXPECT_NEAR(through_tf.x, true_pose.x, 1e-6);
  EXPECT_NEAR(through_tf.y, true_pose.y, 1e-6);
  EXPECT_NEAR(angleDifference(through_tf.theta, true_pose.theta), 0.0, 1e-6);
  // /odom starts at the odom origin, which is the initial pose (2, -1, 0.5) in the map.
  std::lock_guard<std::mutex> lock(mutex_);
  const Pose2D odom = toPose2D(odom_.pose.pose);
  const double c = std::cos(0.5), s = std::sin(0.5);
  EXPECT_NEAR(2.0 + c * odom.x - s * odom.y, true_pose.x, 1e-6);
  EXPECT_NEAR(-1.0 + s * odom.x + c * odom.y, true_pose.y, 1e-6);
}

TEST_F(SimulatorIdealTest, NonFiniteCommandsAreDroppedAndHugeOnesHeldToTheSpeedLimits)
{
  ASSERT_TRUE(waitFor([this] { return still(); }, 10.0));
  const Pose2D start = truth();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  drive(nan, 0.0, 0.5);
  drive(0.0, inf, 0.5);
  const Pose2D after_nan = truth();
  EXPECT_EQ(after_nan.x, start.x);
  EXPECT_EQ(after_nan.y, start.y);
  EXPECT_EQ(after_nan.theta, start.theta);
  // 1e308 in this mode moved the body by 1e308 / physics_rate a step, until its pose overflowed
  // to inf; held to the limits, keeping the curvature, it is (0.5 m/s, 0.5 rad/s)
  // (config/robot.yaml: max_linear_speed 0.5, max_angular_speed 2).
  double v = 0.0, omega = 0.0;
  const ros::Time end = ros::Time::now() + ros::Duration(0.5);
  geometry_msgs::Twist huge;
  huge.linear.x = 1e308;
  huge.angular.z = 1e308;
  ros::Rate rate(20.0);
  while (ros::ok() && ros::Time::now() < end)
  {
    cmd_pub_.publish(huge);
    rate.sleep();
    std::lock_guard<std::mutex> lock(mutex_);
    v = std::max(v, std::abs(truth_.twist.twist.linear.x));
    omega = std::max(omega, std::abs(truth_.twist.twist.angular.z));
  }
  ASSERT_TRUE(waitFor([this] { return still(); }, 10.0));
  EXPECT_NEAR(v, 0.5, 1e-9);
  EXPECT_NEAR(omega, 0.5, 1e-9);
  const Pose2D moved = truth();
  EXPECT_TRUE(isFinite(moved));
  EXPECT_LT(std::hypot(moved.x - start.x, moved.y - start.y), 0.5 * (0.5 + 0.5) + 1e-3);
}

}  // namespace
}  // namespace diff_drive_nav

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_simulator_ideal");
  ros::NodeHandle nh;
  ros::AsyncSpinner spinner(2);
  spinner.start();
  return RUN_ALL_TESTS();
}
