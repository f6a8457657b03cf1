// rostest: the simulator and the motor driver (sim backend) close the loop below cmd_vel.
// Drives the robot through /cmd_vel and checks the true motion (~ground_truth), the wheel
// odometry (/odom), tf map -> base_link, the command watchdog, non-finite commands and a wall.
#include <geometry_msgs/Twist.h>
#include <gtest/gtest.h>

#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <std_msgs/Bool.h>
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
constexpr double kPi = 3.14159265358979323846;
constexpr double kRelativeTolerance = 0.05;  // the required +-5 % on travel, turn and radius
constexpr double kOdometryTolerance = 0.03;  // odometry within 3 % of the true travel
constexpr double kCmdTimeout = 0.5;          // config/motor_driver.yaml
constexpr double kRobotRadius = 0.2;         // config/robot.yaml
constexpr double kMaxLinearSpeed = 0.5;      // config/robot.yaml [m/s]
constexpr double kWallX = 5.0;               // the test map's wall: x >= 5 m
constexpr double kWaitWall = 60.0;           // bounded waits [s of wall time]

/// Pose b expressed in the frame of pose a.
Pose2D relative(const Pose2D& a, const Pose2D& b)
{
  const double c = std::cos(a.theta), s = std::sin(a.theta);
  const double dx = b.x - a.x, dy = b.y - a.y;
  return {c * dx + s * dy, -s * dx + c * dy, angleDifference(b.theta, a.theta)};
}

class SimulatorDriverTest : public testing::Test
{
protected:
  void SetUp() override
  {
    cmd_pub_ = nh_.advertise<geometry_msgs::Twist>("cmd_vel", 10);
    truth_sub_ = nh_.subscribe("simulator/ground_truth", 10, &SimulatorDriverTest::onTruth, this);
    odom_sub_ = nh_.subscribe("odom", 10, &SimulatorDriverTest::onOdom, this);
    collision_sub_ =
        nh_.subscribe("simulator/collision", 10, &SimulatorDriverTest::onCollision, this);
    ASSERT_TRUE(waitFor([this] { return truth_count_ > 0 && odom_count_ > 0; }))
        << "no ground truth or odometry";
    ASSERT_TRUE(waitForStop()) << "the robot does not stand still";
  }

  /// Waits (bounded in wall time) until condition() holds.
  bool waitFor(const std::function<bool()>& condition, double wall_seconds = kWaitWall)
  {
    return pollUntil(mutex_, condition, wall_seconds);
  }

  /// Publishes the twist at 20 Hz of simulated time for duration [s of simulated time].
  void drive(double v, double omega, double duration) { driveFor(cmd_pub_, v, omega, duration); }

  /// Commands zero and waits until the true twist has been ~zero for a while.
  bool waitForStop()
  {
    geometry_msgs::Twist zero;
    for (int i = 0; i < 3; ++i)
      cmd_pub_.publish(zero);
    return waitFor([this] { return stoppedFor() > 0.3; });
  }

  /// How long [s of simulated time] the true twist has been below the stop threshold.
  double stoppedFor() const
  {
    return still_since_.isZero() ? 0.0 : (truth_stamp_ - still_since_).toSec();
  }

  Pose2D truth()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return truth_;
  }
  Pose2D odom()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return odom_;
  }

  void onTruth(const nav_msgs::Odometry::ConstPtr& msg)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    truth_ = toPose2D(msg->pose.pose);
    truth_stamp_ = msg->header.stamp;
    const bool still =
        std::abs(msg->twist.twist.linear.x) < 1e-3 && std::abs(msg->twist.twist.angular.z) < 1e-3;
    if (!still)
      still_since_ = ros::Time();
    else if (still_since_.isZero())
      still_since_ = msg->header.stamp;
    peak_speed_ = std::max(peak_speed_, std::abs(msg->twist.twist.linear.x));
    peak_turn_rate_ = std::max(peak_turn_rate_, std::abs(msg->twist.twist.angular.z));
    ++truth_count_;
  }
  void onOdom(const nav_msgs::Odometry::ConstPtr& msg)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    odom_ = toPose2D(msg->pose.pose);
    ++odom_count_;
  }
  void onCollision(const std_msgs::Bool::ConstPtr& msg)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    collision_ = msg->data;
  }

  /// Drives, stops, and checks the wheel odometry against the truth over the motion.
  void driveAndCompare(double v, double omega, double duration, Pose2D& true_motion)
  {
    const Pose2D truth_start = truth(), odom_start = odom();
    drive(v, omega, duration);
    ASSERT_TRUE(waitForStop());
    true_motion = relative(truth_start, truth());
    const Pose2D odom_motion = relative(odom_start, odom());
    const double travel = std::hypot(true_motion.x, true_motion.y);
    EXPECT_LT(std::hypot(odom_motion.x - true_motion.x, odom_motion.y - true_motion.y),
              kOdometryTolerance * std::max(travel, 0.1))
        << "odometry (" << odom_motion.x << ", " << odom_motion.y << ") vs truth (" << true_motion.x
        << ", " << true_motion.y << ")";
  }

  ros::NodeHandle nh_;
  ros::Publisher cmd_pub_;
  ros::Subscriber truth_sub_, odom_sub_, collision_sub_;
  std::mutex mutex_;
  Pose2D truth_, odom_;
  ros::Time truth_stamp_, still_since_;
  /// Largest |v| [m/s] and |omega| [rad/s] of the truth since the last resetPeaks().
  double peak_speed_ = 0.0, peak_turn_rate_ = 0.0;
  void resetPeaks()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    peak_speed_ = peak_turn_rate_ = 0.0;
  }
  int truth_count_ = 0, odom_count_ = 0;
  bool collision_ = false;
};

TEST_F(SimulatorDriverTest, StraightLineTravelsVTimesT)
{
  Pose2D motion;
  driveAndCompare(0.3, 0.0, 3.0, motion);
  EXPECT_NEAR(motion.x, 0.9, kRelativeTolerance * 0.9);
  EXPECT_NEAR(motion.y, 0.0, 0.02);
  EXPECT_NEAR(motion.theta, 0.0, 0.02);
}

TEST_F(SimulatorDriverTest, TurnInPlaceMakesHalfATurn)
{
  Pose2D motion;
  driveAndCompare(0.0, 1.0, kPi, motion);
  // A half turn wraps to +-pi: compare the magnitude, then check that the centre stayed.
  EXPECT_NEAR(std::abs(motion.theta), kPi, kRelativeTolerance * kPi);
  EXPECT_LT(std::hypot(motion.x, motion.y), 0.02);
}

TEST_F(SimulatorDriverTest, ArcHasRadiusVOverOmega)
{
  Pose2D motion;
  driveAndCompare(0.3, 0.5, 4.0, motion);
  // Chord c and turn dtheta of a circular arc: R = c / (2 sin(dtheta / 2)).
  ASSERT_GT(motion.theta, 0.5);
  const double radius = std::hypot(motion.x, motion.y) / (2.0 * std::sin(motion.theta / 2.0));
  EXPECT_NEAR(radius, 0.6, kRelativeTolerance * 0.6);
}

TEST_F(SimulatorDriverTest, TfMapToBaseLinkIsTheTruth)
{
  drive(0.2, 0.3, 2.0);  // some motion, so odom and map differ by the odometry error
  ASSERT_TRUE(waitForStop());
  tf2_ros::Buffer buffer;
  tf2_ros::TransformListener listener(buffer);
  std::string error;
  ASSERT_TRUE(buffer.canTransform("map", "base_link", ros::Time(0), ros::Duration(10.0), &error))
      << error;
  const Pose2D through_tf =
      toPose2D(buffer.lookupTransform("map", "base_link", ros::Time(0)).transform);
  const Pose2D true_pose = truth();
  EXPECT_NEAR(through_tf.x, true_pose.x, 0.005);
  EXPECT_NEAR(through_tf.y, true_pose.y, 0.005);
  EXPECT_NEAR(angleDifference(through_tf.theta, true_pose.theta), 0.0, 0.005);
}

TEST_F(SimulatorDriverTest, StreamStoppingWithoutZeroStopsTheRobot)
{
  drive(0.3, 0.0, 1.0);  // then silence: no zero command
  const ros::Time last_command = ros::Time::now();
  ASSERT_TRUE(waitFor([this] { return stoppedFor() > 0.2; }));
  std::lock_guard<std::mutex> lock(mutex_);
  const double stopped_after = (still_since_ - last_command).toSec();
  EXPECT_LT(stopped_after, kCmdTimeout + 1.0);
  EXPECT_GT(stopped_after, 0.0) << "the robot stopped before the command ran out";
}

TEST_F(SimulatorDriverTest, NonFiniteCommandsDoNotMoveTheRobot)
{
  const Pose2D start = truth();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  drive(nan, 0.0, 0.5);
  drive(0.0, inf, 0.5);
  drive(-inf, nan, 0.5);
  const Pose2D end = truth();
  EXPECT_LT(std::hypot(end.x - start.x, end.y - start.y), 1e-3);
  EXPECT_NEAR(angleDifference(end.theta, start.theta), 0.0, 1e-3);
  std::lock_guard<std::mutex> lock(mutex_);
  EXPECT_GT(stoppedFor(), 1.0);
}

TEST_F(SimulatorDriverTest, HugeFiniteCommandsDriveAsTheSpeedLimits)
{
  // 1e308 is finite: not dropped like NaN, but scaled down to max_linear_speed /
  // max_angular_speed (robot.yaml), keeping the curvature, before the wheels are computed: (1e308,
  // 1e308) is (0.5 m/s, 0.5 rad/s), and nothing overflows to inf or NaN on the way. The robot
  // must move as it does on that command itself (forward first, then back along the same arc).
  const auto peaks = [this]
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return std::make_pair(peak_speed_, peak_turn_rate_);
  };
  const Pose2D start = truth();
  resetPeaks();
  drive(kMaxLinearSpeed, kMaxLinearSpeed, 1.0);
  ASSERT_TRUE(waitForStop());
  const auto limit = peaks();
  resetPeaks();
  drive(-1e308, -1e308, 1.0);
  ASSERT_TRUE(waitForStop());
  const auto huge = peaks();
  const Pose2D end = truth();
  EXPECT_TRUE(isFinite(end));
  EXPECT_GT(limit.first, 0.8 * kMaxLinearSpeed) << "the command at the limits did not drive";
  EXPECT_NEAR(huge.first, limit.first, 0.02) << "peak |v| [m/s]: on 1e308 vs at the limit";
  EXPECT_NEAR(huge.second, limit.second, 0.02) << "peak |omega| [rad/s]: on 1e308 vs at the limit";
  // Back along the arc it came: near the start again.
  EXPECT_LT(std::hypot(end.x - start.x, end.y - start.y), 0.1);
}

TEST_F(SimulatorDriverTest, TheRobotStopsAtAWall)
{
  // Face +x with a proportional turn, then drive into the wall at x = kWallX.
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(kWaitWall);
  while (ros::ok() && std::abs(truth().theta) > 0.02 && ros::WallTime::now() < deadline)
    drive(0.0, std::clamp(-2.0 * truth().theta, -1.5, 1.5), 0.05);
  ASSERT_TRUE(waitForStop());
  EXPECT_TRUE(waitFor([this] { return !collision_; }, 1.0));
  const double contact_x = kWallX - kRobotRadius;
  const double distance = contact_x - truth().x;
  ASSERT_GT(distance, 0.5);
  drive(0.5, 0.0, distance / 0.5 + 1.5);  // keeps pushing for a while after the contact
  EXPECT_TRUE(waitFor([this] { return collision_; }, 5.0)) << "no collision reported";
  EXPECT_LT(truth().x, contact_x + 1e-6) << "the robot entered the wall";
  EXPECT_GT(truth().x, contact_x - 0.02) << "the robot stopped short of the wall";
}

/// A 10 m x 10 m map around the start, free except the wall x >= kWallX (latched, like
/// map_publisher's).
nav_msgs::OccupancyGrid testMap()
{
  nav_msgs::OccupancyGrid map;
  map.header.frame_id = "map";
  map.info.resolution = 0.05f;
  map.info.width = 200;
  map.info.height = 200;
  map.info.origin.position.x = -3.0;
  map.info.origin.position.y = -4.0;
  map.info.origin.orientation.w = 1.0;
  map.data.assign(map.info.width * map.info.height, 0);
  const unsigned wall_col = static_cast<unsigned>(std::lround((kWallX + 3.0) / 0.05));
  for (unsigned row = 0; row < map.info.height; ++row)
    for (unsigned col = wall_col; col < map.info.width; ++col)
      map.data[row * map.info.width + col] = 100;
  return map;
}

}  // namespace
}  // namespace diff_drive_nav

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_simulator_driver");
  ros::NodeHandle nh;
  ros::Publisher map_pub = nh.advertise<nav_msgs::OccupancyGrid>("map", 1, true);
  map_pub.publish(diff_drive_nav::testMap());
  ros::AsyncSpinner spinner(2);
  spinner.start();
  return RUN_ALL_TESTS();
}
