// The simulator's obstacle messages without a roscore: markers to obstacles and back, the
// actions, and the ~obstacles parameter list.
#include <gtest/gtest.h>

#include "expect_rejected.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "diff_drive_nav/ros/conversions.h"
#include "diff_drive_nav/ros/obstacle_markers.h"

namespace diff_drive_nav
{
namespace
{
constexpr double kExact = 1e-12;

visualization_msgs::Marker marker(const std::string& ns, int type, int action, const Pose2D& pose,
                                  double scale_x, double scale_y)
{
  visualization_msgs::Marker m;
  m.header.frame_id = "map";
  m.ns = ns;
  m.type = type;
  m.action = action;
  m.pose = toPoseMsg(pose);
  m.scale.x = scale_x;
  m.scale.y = scale_y;
  return m;
}

TEST(ObstacleMarkers, CylinderAndCubeBecomeCircleAndBox)
{
  const Obstacle circle = obstacleFromMarker(
      marker("post", visualization_msgs::Marker::CYLINDER, 0, {1.0, 2.0, 0.0}, 0.3, 0.3));
  EXPECT_EQ(circle.id, "post");
  EXPECT_EQ(circle.shape, Obstacle::Shape::kCircle);
  EXPECT_NEAR(circle.radius, 0.15, kExact);
  const Obstacle box = obstacleFromMarker(
      marker("crate", visualization_msgs::Marker::CUBE, 0, {3.0, 1.0, 0.5}, 0.8, 0.4));
  EXPECT_EQ(box.shape, Obstacle::Shape::kBox);
  EXPECT_NEAR(box.pose.theta, 0.5, 1e-9);
  EXPECT_NEAR(box.half_length, 0.4, kExact);
  EXPECT_NEAR(box.half_width, 0.2, kExact);
  EXPECT_THROW(obstacleFromMarker(marker("s", visualization_msgs::Marker::SPHERE, 0, {}, 1, 1)),
               std::invalid_argument);
  EXPECT_THROW(obstacleFromMarker(marker("z", visualization_msgs::Marker::CYLINDER, 0, {}, 0, 0)),
               std::invalid_argument);
}

TEST(ObstacleMarkers, ActionsAddMoveDeleteAndClear)
{
  ObstacleSet set;
  visualization_msgs::MarkerArray update;
  update.markers = {marker("a", visualization_msgs::Marker::CYLINDER,
                           visualization_msgs::Marker::ADD, {1.0, 0.0, 0.0}, 0.2, 0.2),
                    marker("b", visualization_msgs::Marker::CUBE, visualization_msgs::Marker::ADD,
                           {2.0, 0.0, 0.0}, 0.2, 0.2),
                    marker("a", visualization_msgs::Marker::CYLINDER,
                           visualization_msgs::Marker::MODIFY, {1.5, 0.0, 0.0}, 0.2, 0.2)};
  applyObstacleMarkers(update, "map", set);
  ASSERT_EQ(set.all().size(), 2u);
  EXPECT_NEAR(set.rayDistance(0.0, 0.0, 0.0), 1.4, 1e-9) << "a was moved to x = 1.5";
  update.markers = {marker("a", 0, visualization_msgs::Marker::DELETE, {}, 0, 0)};
  applyObstacleMarkers(update, "map", set);
  ASSERT_EQ(set.all().size(), 1u);
  EXPECT_EQ(set.all()[0].id, "b");
  update.markers = {marker("", 0, visualization_msgs::Marker::DELETEALL, {}, 0, 0)};
  applyObstacleMarkers(update, "map", set);
  EXPECT_TRUE(set.empty());
  update.markers = {marker("c", visualization_msgs::Marker::CYLINDER, 0, {}, 0.2, 0.2)};
  update.markers[0].header.frame_id = "odom";
  EXPECT_THROW(applyObstacleMarkers(update, "map", set), std::invalid_argument);
}

TEST(ObstacleMarkers, PublishedMarkersReadBackAsTheSameObstacles)
{
  ObstacleSet set;
  set.add(Obstacle::circle("post", 1.0, 2.0, 0.15));
  set.add(Obstacle::box("crate", {3.0, 1.0, 0.5}, 0.8, 0.4));
  const visualization_msgs::MarkerArray markers = toObstacleMarkers(set, "map", ros::Time());
  ASSERT_EQ(markers.markers.size(), 3u);
  EXPECT_EQ(markers.markers[0].action, visualization_msgs::Marker::DELETEALL);
  ObstacleSet read_back;
  applyObstacleMarkers(markers, "map", read_back);
  ASSERT_EQ(read_back.all().size(), 2u);
  int hits = 0;
  for (double angle = -M_PI; angle < M_PI; angle += 0.05)
  {
    const double expected = set.rayDistance(0.0, 0.0, angle);
    const double actual = read_back.rayDistance(0.0, 0.0, angle);
    if (std::isinf(expected))
    {
      EXPECT_TRUE(std::isinf(actual)) << "angle " << angle;
      continue;
    }
    ++hits;
    EXPECT_NEAR(actual, expected, 1e-9) << "angle " << angle;
  }
  EXPECT_GT(hits, 2) << "the rays must meet both obstacles";
}

TEST(ObstaclesParam, ListOfCirclesAndBoxes)
{
  XmlRpc::XmlRpcValue list;
  list[0]["name"] = "post";
  list[0]["shape"] = "circle";
  list[0]["x"] = 1;  // an integer is a number too
  list[0]["y"] = 2.0;
  list[0]["radius"] = 0.15;
  list[1]["name"] = "crate";
  list[1]["shape"] = "box";
  list[1]["x"] = 3.0;
  list[1]["y"] = 1.0;
  list[1]["yaw"] = 0.5;
  list[1]["length"] = 0.8;
  list[1]["width"] = 0.4;
  const std::vector<Obstacle> obstacles = obstaclesFromParam(list);
  ASSERT_EQ(obstacles.size(), 2u);
  EXPECT_NEAR(obstacles[0].pose.x, 1.0, kExact);
  EXPECT_NEAR(obstacles[0].radius, 0.15, kExact);
  EXPECT_EQ(obstacles[1].shape, Obstacle::Shape::kBox);
  EXPECT_NEAR(obstacles[1].half_length, 0.4, kExact);

  list[1].clear();
  list[1]["name"] = "crate";
  list[1]["shape"] = "box";
  list[1]["x"] = 3.0;
  list[1]["y"] = 1.0;
  list[1]["length"] = 0.8;  // no width
  expectInvalidArgumentNaming([&list] { obstaclesFromParam(list); },
                              "obstacles[1]: missing key 'width'");
  list[1]["shape"] = "sphere";
  EXPECT_THROW(obstaclesFromParam(list), std::invalid_argument);
}

}  // namespace
}  // namespace diff_drive_nav
