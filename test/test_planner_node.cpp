// rostest: map_publisher serves the map, prm_planner answers ~make_plan and
// /move_base_simple/goal. The map and the query points come as private parameters, so one
// executable covers the default map and the third-party ones.
#include <geometry_msgs/PoseStamped.h>
#include <gtest/gtest.h>
#include <nav_msgs/GetMap.h>
#include <nav_msgs/GetPlan.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <tf2/LinearMath/Quaternion.h>
#include <tf2_ros/static_transform_broadcaster.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "diff_drive_nav/ros/map_publisher_node.h"
#include "expect_rejected.h"
#include "wait_for.h"

namespace
{
constexpr double kWaitSeconds = 30.0;
constexpr double kPoseTolerance = 1e-6;  // poses pass through float-free double fields [m, rad]

double param(const std::string& name)
{
  double value = NAN;
  if (!ros::param::get("~" + name, value))
    ADD_FAILURE() << "missing test parameter ~" << name;
  return value;
}

geometry_msgs::PoseStamped poseStamped(double x, double y, double yaw)
{
  geometry_msgs::PoseStamped pose;
  pose.header.frame_id = "map";
  pose.pose.position.x = x;
  pose.pose.position.y = y;
  pose.pose.orientation.z = std::sin(yaw / 2.0);
  pose.pose.orientation.w = std::cos(yaw / 2.0);
  return pose;
}

double yawOf(const geometry_msgs::Pose& pose)
{
  return 2.0 * std::atan2(pose.orientation.z, pose.orientation.w);
}

/// Keeps the latest message of a topic.
template <typename Message>
class Latest
{
public:
  explicit Latest(const std::string& topic)
  {
    subscriber_ = nh_.subscribe<Message>(topic, 1,
                                         [this](const typename Message::ConstPtr& m)
                                         {
                                           message_ = m;
                                           ++count_;
                                         });
  }

  /// Waits (bounded) until more than `seen` messages arrived.
  bool waitForMoreThan(int seen) const
  {
    return diff_drive_nav::waitUntil([&] { return count_ > seen; }, kWaitSeconds);
  }

  typename Message::ConstPtr message_;
  int count_ = 0;

private:
  ros::NodeHandle nh_;
  ros::Subscriber subscriber_;
};

/// Every point along the path, sampled finely, lies in a cell of the inflated map the corner
/// check counts as free: 0 (admissible centre) or kPartlyFreeCell (50: the clearance is exact,
/// so a path may pass through the admissible part of a cell whose centre is not).
void expectInFreeSpace(const nav_msgs::OccupancyGrid& inflated, const nav_msgs::Path& path)
{
  const double resolution = inflated.info.resolution;
  const double origin_x = inflated.info.origin.position.x;
  const double origin_y = inflated.info.origin.position.y;
  for (std::size_t i = 1; i < path.poses.size(); ++i)
  {
    const auto& a = path.poses[i - 1].pose.position;
    const auto& b = path.poses[i].pose.position;
    const int samples = static_cast<int>(std::hypot(b.x - a.x, b.y - a.y) / (resolution / 10)) + 1;
    for (int k = 0; k <= samples; ++k)
    {
      const double t = static_cast<double>(k) / samples;
      const int col = static_cast<int>(std::floor((a.x + t * (b.x - a.x) - origin_x) / resolution));
      const int row = static_cast<int>(std::floor((a.y + t * (b.y - a.y) - origin_y) / resolution));
      ASSERT_TRUE(col >= 0 && row >= 0 && col < static_cast<int>(inflated.info.width) &&
                  row < static_cast<int>(inflated.info.height));
      const int value = inflated.data[row * inflated.info.width + col];
      ASSERT_TRUE(value == 0 || value == 50) << value << ", segment " << i << " at t = " << t;
    }
  }
}

void expectEndpoints(const nav_msgs::Path& path, const geometry_msgs::PoseStamped& start,
                     const geometry_msgs::PoseStamped& goal)
{
  ASSERT_GE(path.poses.size(), 2u);
  EXPECT_EQ(path.header.frame_id, "map");
  EXPECT_NEAR(path.poses.front().pose.position.x, start.pose.position.x, kPoseTolerance);
  EXPECT_NEAR(path.poses.front().pose.position.y, start.pose.position.y, kPoseTolerance);
  EXPECT_NEAR(path.poses.back().pose.position.x, goal.pose.position.x, kPoseTolerance);
  EXPECT_NEAR(path.poses.back().pose.position.y, goal.pose.position.y, kPoseTolerance);
  EXPECT_NEAR(yawOf(path.poses.back().pose), yawOf(goal.pose), kPoseTolerance);
}

TEST(MapPublisher, ServesTheMapItPublishes)
{
  Latest<nav_msgs::OccupancyGrid> map("/map");
  ASSERT_TRUE(map.waitForMoreThan(0));
  ASSERT_TRUE(ros::service::waitForService("/static_map", ros::Duration(kWaitSeconds)));
  nav_msgs::GetMap service;
  ASSERT_TRUE(ros::service::call("/static_map", service));
  const nav_msgs::OccupancyGrid& served = service.response.map;
  EXPECT_EQ(served.header.frame_id, "map");
  EXPECT_EQ(served.info.width, static_cast<unsigned>(param("map_width")));
  EXPECT_EQ(served.info.height, static_cast<unsigned>(param("map_height")));
  EXPECT_NEAR(served.info.resolution, param("map_resolution"), 1e-6);
  EXPECT_EQ(served.info.width, map.message_->info.width);
  EXPECT_EQ(served.data, map.message_->data);
}

TEST(MapPublisher, ABadMapFileThrowsBeforeAnythingIsAdvertised)
{
  // The node class in this process, in a namespace of its own: it must fail in its constructor,
  // naming the file, with no topic or service left behind.
  ros::NodeHandle nh("broken");
  ros::NodeHandle private_nh("broken/map_publisher");
  const std::string missing = "no_such_folder/no_such_map.yaml";
  private_nh.setParam("map_file", missing);
  diff_drive_nav::expectInvalidArgumentNaming(
      [&] { diff_drive_nav::MapPublisherNode node(nh, private_nh); }, missing);
  ros::master::V_TopicInfo topics;
  ASSERT_TRUE(ros::master::getTopics(topics));
  for (const auto& topic : topics)
    EXPECT_NE(topic.name.rfind("/broken/", 0), 0u) << topic.name << " was advertised";
  EXPECT_FALSE(ros::service::exists("/broken/static_map", false));
}

class PlannerNodeTest : public testing::Test
{
protected:
  void SetUp() override
  {
    ASSERT_TRUE(inflated_.waitForMoreThan(0)) << "no /prm_planner/inflated_map";
    ASSERT_TRUE(
        ros::service::waitForService("/prm_planner/make_plan", ros::Duration(kWaitSeconds)));
    start_ = poseStamped(param("start_x"), param("start_y"), param("start_yaw"));
    goal_ = poseStamped(param("goal_x"), param("goal_y"), param("goal_yaw"));
  }

  nav_msgs::Path makePlan(const geometry_msgs::PoseStamped& start,
                          const geometry_msgs::PoseStamped& goal)
  {
    nav_msgs::GetPlan service;
    service.request.start = start;
    service.request.goal = goal;
    EXPECT_TRUE(ros::service::call("/prm_planner/make_plan", service));
    return service.response.plan;
  }

  Latest<nav_msgs::OccupancyGrid> inflated_{"/prm_planner/inflated_map"};
  geometry_msgs::PoseStamped start_, goal_;
};

TEST_F(PlannerNodeTest, MakePlanIsCollisionFreeWithExactEndpoints)
{
  const nav_msgs::Path path = makePlan(start_, goal_);
  expectEndpoints(path, start_, goal_);
  expectInFreeSpace(*inflated_.message_, path);
  // The same query again on the kept roadmap gives the same plan.
  const nav_msgs::Path again = makePlan(start_, goal_);
  ASSERT_EQ(again.poses.size(), path.poses.size());
  for (std::size_t i = 0; i < path.poses.size(); ++i)
    EXPECT_NEAR(again.poses[i].pose.position.x, path.poses[i].pose.position.x, kPoseTolerance);
}

TEST_F(PlannerNodeTest, AGoalInAnObstacleGivesAnEmptyPlan)
{
  const nav_msgs::Path path =
      makePlan(start_, poseStamped(param("blocked_x"), param("blocked_y"), 0.0));
  EXPECT_TRUE(path.poses.empty());
  const nav_msgs::Path off_map = makePlan(start_, poseStamped(1e4, 1e4, 0.0));
  EXPECT_TRUE(off_map.poses.empty());
}

TEST_F(PlannerNodeTest, AGoalOnMoveBaseSimplePublishesThePlanFromTheRobotPose)
{
  // The robot stands at the start: map -> base_link, as the simulator would publish it.
  tf2_ros::StaticTransformBroadcaster broadcaster;
  geometry_msgs::TransformStamped robot;
  robot.header.stamp = ros::Time::now();
  robot.header.frame_id = "map";
  robot.child_frame_id = "base_link";
  robot.transform.translation.x = start_.pose.position.x;
  robot.transform.translation.y = start_.pose.position.y;
  robot.transform.rotation = start_.pose.orientation;
  broadcaster.sendTransform(robot);

  ros::NodeHandle nh;
  Latest<nav_msgs::Path> plan("/plan");
  ros::Publisher goal_publisher =
      nh.advertise<geometry_msgs::PoseStamped>("/move_base_simple/goal", 1);
  ASSERT_TRUE(diff_drive_nav::waitUntil([&] { return goal_publisher.getNumSubscribers() > 0; },
                                        kWaitSeconds));
  const int seen = plan.count_;  // /plan is latched: an earlier plan may be there already
  goal_publisher.publish(goal_);
  ASSERT_TRUE(plan.waitForMoreThan(seen));
  expectEndpoints(*plan.message_, start_, goal_);
  EXPECT_NEAR(yawOf(plan.message_->poses.front().pose), yawOf(start_.pose), kPoseTolerance);
  expectInFreeSpace(*inflated_.message_, *plan.message_);

  // A goal in an obstacle: an empty /plan, so whoever follows the old plan stops.
  const int before_failure = plan.count_;
  goal_publisher.publish(poseStamped(param("blocked_x"), param("blocked_y"), 0.0));
  ASSERT_TRUE(plan.waitForMoreThan(before_failure));
  EXPECT_TRUE(plan.message_->poses.empty());
}

TEST_F(PlannerNodeTest, ANewMapRebuildsTheRoadmap)
{
  // An empty 6 m x 4 m room: the inflated map follows it and a plan across it is straight.
  nav_msgs::OccupancyGrid room;
  room.header.frame_id = "map";
  room.info.width = 60;
  room.info.height = 40;
  room.info.resolution = 0.1f;
  room.info.origin.orientation.w = 1.0;
  room.data.assign(60 * 40, 0);
  ros::NodeHandle nh;
  ros::Publisher map_publisher = nh.advertise<nav_msgs::OccupancyGrid>("/map", 1, true);
  const int seen = inflated_.count_;
  map_publisher.publish(room);
  ASSERT_TRUE(inflated_.waitForMoreThan(seen));
  EXPECT_EQ(inflated_.message_->info.width, 60u);
  EXPECT_EQ(inflated_.message_->info.height, 40u);
  const geometry_msgs::PoseStamped start = poseStamped(1.0, 1.0, 0.0);
  const geometry_msgs::PoseStamped goal = poseStamped(5.0, 3.0, 0.5);
  const nav_msgs::Path path = makePlan(start, goal);
  expectEndpoints(path, start, goal);
  EXPECT_EQ(path.poses.size(), 2u);
}

}  // namespace

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_planner_node");
  ros::AsyncSpinner spinner(1);
  spinner.start();
  return RUN_ALL_TESTS();
}
