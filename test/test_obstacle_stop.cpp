// rostests of unplanned obstacles (a marker on /simulator/obstacle_updates, seen in /scan).
// obstacle_stop.test (ObstacleStop.*): the controller stops before an obstacle dropped on its
// trajectory without contact, waits, and when it is removed resumes the same trajectory and
// arrives; a trajectory along a wall of the map is not stopped.
// obstacle_detour.test (ObstacleDetour.*, the whole autonomy): an obstacle left on the path
// makes the planner plan around it after replan_timeout, and the robot arrives.
// Every wait is bounded and waits for a condition.
#include <geometry_msgs/PoseStamped.h>
#include <gtest/gtest.h>

#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <std_msgs/Bool.h>
#include <std_msgs/String.h>
#include <visualization_msgs/MarkerArray.h>
#include "wait_for.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "diff_drive_nav/ControllerState.h"
#include "diff_drive_nav/core/spline_trajectory.h"
#include "diff_drive_nav/ros/conversions.h"
#include "diff_drive_nav/ros/trajectory_conversions.h"

namespace diff_drive_nav
{
namespace
{
constexpr double kRobotRadius = 0.20;     // config/robot.yaml [m]
constexpr double kXyTolerance = 0.02;     // the controller's goal tolerance [m]
constexpr double kStartupTimeout = 30.0;  // [s] wall time
constexpr double kTaskTimeout = 60.0;     // [s] wall time per drive
constexpr double kSpeed = 0.4;            // trajectory timing [m/s]
// The post: 0.15 m radius, 1.5 m ahead of the start (contact at x = post - radius - R).
constexpr double kPostX = 2.5, kPostY = 1.0, kPostRadius = 0.15;
// Still: over kStillMessages ground-truth messages (50 Hz) the robot moves less than this.
constexpr double kStillDistance = 0.005;  // [m]
constexpr int kStillMessages = 50;

class ObstacleStop : public ::testing::Test
{
protected:
  void SetUp() override
  {
    truth_subscriber_ = nh_.subscribe("simulator/ground_truth", 10, &ObstacleStop::onTruth, this);
    collision_subscriber_ =
        nh_.subscribe("simulator/collision", 10, &ObstacleStop::onCollision, this);
    state_subscriber_ = nh_.subscribe("controller/state", 100, &ObstacleStop::onState, this);
    guard_subscriber_ =
        nh_.subscribe("controller/obstacle_state", 10, &ObstacleStop::onGuard, this);
    scan_subscriber_ = nh_.subscribe("scan", 1, &ObstacleStop::onScan, this);
    obstacles_subscriber_ =
        nh_.subscribe("simulator/obstacles", 10, &ObstacleStop::onObstacles, this);
    trajectory_publisher_ = nh_.advertise<Trajectory>("trajectory", 1);
    updates_publisher_ =
        nh_.advertise<visualization_msgs::MarkerArray>("simulator/obstacle_updates", 10);
    ASSERT_TRUE(waitFor([this] { return truth_count_ > 0 && scan_count_ > 0; }, kStartupTimeout))
        << "no /simulator/ground_truth or /scan";
    ASSERT_TRUE(waitFor(
        [this]
        {
          return trajectory_publisher_.getNumSubscribers() > 0 &&
                 updates_publisher_.getNumSubscribers() > 0 && !guard_state_.empty();
        },
        kStartupTimeout))
        << "the controller or the simulator is not connected";
  }

  bool waitFor(const std::function<bool()>& condition, double timeout)
  {
    return spinUntil(condition, timeout);
  }

  void onTruth(const nav_msgs::Odometry& msg)
  {
    const Pose2D pose = toPose2D(msg.pose.pose);
    if (truth_count_ > 0)
      travelled_ += std::hypot(pose.x - truth_.x, pose.y - truth_.y);
    truth_ = pose;
    ++truth_count_;
  }
  void onCollision(const std_msgs::Bool& msg) { collided_ = collided_ || msg.data; }
  void onState(const ControllerState& msg)
  {
    state_ = msg;
    if (!msg.goal_reached)
      unreached_stamp_ = msg.header.stamp;
  }
  void onGuard(const std_msgs::String& msg)
  {
    guard_state_ = msg.data;
    stopped_ever_ = stopped_ever_ || msg.data == "stopped";
    blocked_ever_ = blocked_ever_ || msg.data == "blocked";
  }
  void onScan(const sensor_msgs::LaserScan& msg)
  {
    scan_ = msg;
    ++scan_count_;
  }
  void onObstacles(const visualization_msgs::MarkerArray& msg)
  {
    obstacle_markers_ = static_cast<int>(msg.markers.size()) - 1;  // the first one is DELETEALL
  }

  /// A rest-to-rest straight spline from the robot's position to (x, y), heading 0.
  Trajectory straightTo(double x, double y)
  {
    const std::vector<Eigen::Vector2d> points{{truth_.x, truth_.y}, {x, y}};
    const double duration = (points[1] - points[0]).norm() / kSpeed;
    return toMsg(fitRestToRestTrajectory({0.0, duration}, points, 0.0), "map", ros::Time::now());
  }

  void setPost(bool present, double x = kPostX)
  {
    visualization_msgs::MarkerArray update;
    visualization_msgs::Marker marker;
    marker.header.frame_id = "map";
    marker.ns = "post";
    marker.action = present ? visualization_msgs::Marker::ADD : visualization_msgs::Marker::DELETE;
    marker.type = visualization_msgs::Marker::CYLINDER;
    marker.pose.position.x = x;
    marker.pose.position.y = kPostY;
    marker.pose.orientation.w = 1.0;
    marker.scale.x = marker.scale.y = 2.0 * kPostRadius;
    marker.scale.z = 0.4;
    update.markers.push_back(marker);
    updates_publisher_.publish(update);
    ASSERT_TRUE(waitFor([&] { return obstacle_markers_ == (present ? 1 : 0); }, 5.0))
        << "the simulator did not take the obstacle update";
  }

  bool waitStill()
  {
    while (true)
    {
      const int first = truth_count_;
      const Pose2D start = truth_;
      if (!waitFor([&] { return truth_count_ >= first + kStillMessages; }, 5.0))
        return false;
      if (std::hypot(truth_.x - start.x, truth_.y - start.y) < kStillDistance)
        return true;
    }
  }

  /// The controller says "reached" for a task sent at `since`: after a state that did not (the
  /// controller goes on saying "reached" for the last task until it takes the new one, and this
  /// test's clock may lag behind its own by a few of its cycles).
  bool reachedSince(const ros::Time& since) const
  {
    return state_.goal_reached && state_.header.stamp >= since && unreached_stamp_ >= since;
  }

  bool waitReached(const ros::Time& since)
  {
    return waitFor([&] { return reachedSince(since); }, kTaskTimeout);
  }

  ros::NodeHandle nh_;
  ros::Subscriber truth_subscriber_, collision_subscriber_, state_subscriber_, guard_subscriber_,
      scan_subscriber_, obstacles_subscriber_;
  ros::Publisher trajectory_publisher_, updates_publisher_;
  Pose2D truth_;
  int truth_count_ = 0;
  double travelled_ = 0.0;  ///< Path length of the true pose since the start [m]
  bool collided_ = false;
  ControllerState state_;
  ros::Time unreached_stamp_;  ///< Of the last ~state that did not say goal_reached
  std::string guard_state_;
  bool stopped_ever_ = false;
  bool blocked_ever_ = false;
  sensor_msgs::LaserScan scan_;
  int scan_count_ = 0;
  int obstacle_markers_ = -1;
};

TEST_F(ObstacleStop, StopsBeforeADroppedObstacleAndResumesWhenItIsRemoved)
{
  setPost(true);
  // The scan sees the post straight ahead at its analytic range (laser 0.1 m ahead of base_link).
  const int scans = scan_count_;
  ASSERT_TRUE(waitFor([&] { return scan_count_ > scans + 1; }, 5.0));
  const std::size_t ahead = static_cast<std::size_t>(
      std::lround(-scan_.angle_min / scan_.angle_increment));  // the beam along laser_link's x
  ASSERT_LT(ahead, scan_.ranges.size());
  EXPECT_NEAR(scan_.ranges[ahead], kPostX - kPostRadius - (truth_.x + 0.1), 0.03);

  const Trajectory trajectory = straightTo(3.5, 1.0);
  const ros::Time sent = ros::Time::now();
  trajectory_publisher_.publish(trajectory);
  ASSERT_TRUE(waitFor([&] { return guard_state_ == "stopped"; }, kTaskTimeout))
      << "never stopped for the post; robot at x = " << truth_.x;
  ASSERT_TRUE(waitStill());
  // It stops corridor_margin + stop_distance before contact, give or take the tracking error.
  const double contact_x = kPostX - kPostRadius - kRobotRadius;
  const double planned_gap = ros::param::param("controller/obstacle_corridor_margin", 0.0) +
                             ros::param::param("controller/obstacle_stop_distance", 0.0);
  EXPECT_LT(truth_.x, contact_x) << "stopped beyond contact";
  EXPECT_NEAR(truth_.x, contact_x - planned_gap, 0.05);
  EXPECT_FALSE(collided_);
  EXPECT_EQ(guard_state_, "stopped");
  EXPECT_FALSE(state_.goal_reached);
  RecordProperty("stop_gap_mm", std::to_string(1e3 * (contact_x - truth_.x)));

  const ros::Time removed = ros::Time::now();
  setPost(false);
  ASSERT_TRUE(waitReached(sent)) << "not arrived after the post was removed; at x = " << truth_.x;
  EXPECT_NEAR(truth_.x, 3.5, kXyTolerance);
  EXPECT_NEAR(truth_.y, 1.0, kXyTolerance);
  EXPECT_FALSE(collided_);
  EXPECT_EQ(guard_state_, "clear");
  RecordProperty("resume_to_arrival_s", std::to_string((ros::Time::now() - removed).toSec()));
}

TEST_F(ObstacleStop, AWallBesideThePathDoesNotStopTheRobot)
{
  // Along the room's south wall (face at y = 0.1 m): 0.1 m outside the robot's disc, so outside
  // the contact corridor, but inside the corridor for unexplained points (the .test widens it):
  // only the map explaining those points lets the robot pass.
  const double corridor =
      kRobotRadius + ros::param::param("controller/obstacle_corridor_margin", 0.0);
  ASSERT_GT(corridor, 0.3) << "the .test must widen the corridor beyond the wall";
  const Trajectory to_wall = straightTo(1.0, 0.4);
  const ros::Time sent = ros::Time::now();
  trajectory_publisher_.publish(to_wall);
  ASSERT_TRUE(waitReached(sent));
  stopped_ever_ = false;
  const ros::Time along_sent = ros::Time::now();
  trajectory_publisher_.publish(straightTo(3.0, 0.4));
  ASSERT_TRUE(waitReached(along_sent));
  EXPECT_FALSE(stopped_ever_);
  EXPECT_NEAR(truth_.x, 3.0, kXyTolerance);
  EXPECT_FALSE(collided_);
}

/// Scans at 1 kHz in a frame tf does not know took the place of the real ones,
/// which then never reached the obstacle check: the robot was held (stale scan) for good.
TEST_F(ObstacleStop, AFloodOfScansInAnUnknownFrameDoesNotHideTheRealOnes)
{
  const ros::Time back_sent = ros::Time::now();
  trajectory_publisher_.publish(straightTo(1.0, 1.0));
  ASSERT_TRUE(waitReached(back_sent));
  ros::Publisher flood_publisher = nh_.advertise<sensor_msgs::LaserScan>("scan", 10);
  ASSERT_TRUE(waitFor([&] { return flood_publisher.getNumSubscribers() > 0; }, kStartupTimeout));
  sensor_msgs::LaserScan bogus = scan_;
  bogus.header.frame_id = "nowhere";
  std::fill(bogus.ranges.begin(), bogus.ranges.end(), bogus.range_max);  // all free
  std::atomic<bool> flooding{true};
  std::thread flood(
      [&]
      {
        while (flooding && ros::ok())
        {
          bogus.header.stamp = ros::Time::now();
          flood_publisher.publish(bogus);
          std::this_thread::sleep_for(std::chrono::milliseconds(1));
        }
      });
  setPost(true);
  stopped_ever_ = false;
  const ros::Time sent = ros::Time::now();
  trajectory_publisher_.publish(straightTo(3.5, 1.0));
  const bool stopped = waitFor([&] { return guard_state_ == "stopped"; }, kTaskTimeout);
  const double stop_x = truth_.x;
  setPost(false);
  const bool reached = waitReached(sent);
  flooding = false;
  flood.join();
  EXPECT_TRUE(stopped) << "the post was not seen; robot at x = " << stop_x;
  EXPECT_LT(stop_x, kPostX - kPostRadius - kRobotRadius) << "stopped beyond contact";
  EXPECT_TRUE(reached) << "not arrived after the post was removed; at x = " << truth_.x;
  EXPECT_FALSE(collided_);
}

using ObstacleDetour = ObstacleStop;

TEST_F(ObstacleDetour, AnObstacleLeftOnThePathIsPlannedAround)
{
  // The post on the straight path to a goal in the same room; it stays there.
  const double post_x = 2.3;
  setPost(true, post_x);
  ros::Publisher goal_publisher =
      nh_.advertise<geometry_msgs::PoseStamped>("move_base_simple/goal", 1);
  ASSERT_TRUE(waitFor([&] { return goal_publisher.getNumSubscribers() > 0; }, kStartupTimeout));
  geometry_msgs::PoseStamped goal;
  goal.header.frame_id = "map";
  goal.header.stamp = ros::Time::now();
  goal.pose.position.x = 3.5;
  goal.pose.position.y = 1.0;
  goal.pose.orientation.w = 1.0;
  const ros::Time sent = ros::Time::now();
  const double start_travelled = travelled_;
  goal_publisher.publish(goal);
  ASSERT_TRUE(waitFor([&] { return blocked_ever_; }, kTaskTimeout))
      << "never blocked by the post; robot at x = " << truth_.x;
  EXPECT_LT(truth_.x, post_x - kPostRadius - kRobotRadius) << "stopped beyond contact";
  ASSERT_TRUE(waitFor([&] { return reachedSince(sent); }, 2.0 * kTaskTimeout))
      << "no detour to the goal; at (" << truth_.x << ", " << truth_.y << "), obstacle state "
      << guard_state_;
  EXPECT_NEAR(truth_.x, 3.5, kXyTolerance);
  EXPECT_NEAR(truth_.y, 1.0, kXyTolerance);
  EXPECT_FALSE(collided_) << "touched the post or a wall";
  const double travelled = travelled_ - start_travelled;
  EXPECT_GT(travelled, 2.5) << "cannot have gone round the post on the straight line";
  RecordProperty("path_travelled_m", std::to_string(travelled));
  RecordProperty("detour_extra_m", std::to_string(travelled - 2.5));
  RecordProperty("time_to_goal_s", std::to_string((ros::Time::now() - sent).toSec()));
}

}  // namespace
}  // namespace diff_drive_nav

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_obstacle_stop");
  return RUN_ALL_TESTS();
}
