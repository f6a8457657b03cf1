#include "diff_drive_nav/ros/conversions.h"

#include <tf2/LinearMath/Matrix3x3.h>
#include <tf2/LinearMath/Quaternion.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "diff_drive_nav/core/angles.h"

namespace diff_drive_nav
{
double yawFromQuaternion(const geometry_msgs::Quaternion& q)
{
  // Normalised first, by the largest component and then the norm, so that neither huge
  // components (1e200: the squared norm overflows and tf2 reads the identity) nor tiny ones
  // underflow. A quaternion with a non-finite or no non-zero component has no yaw: NaN.
  const double scale = std::max({std::abs(q.x), std::abs(q.y), std::abs(q.z), std::abs(q.w)});
  if (!std::isfinite(scale) || scale == 0.0)
    return std::nan("");
  double x = q.x / scale, y = q.y / scale, z = q.z / scale, w = q.w / scale;
  const double norm = std::sqrt(x * x + y * y + z * z + w * w);
  x /= norm;
  y /= norm;
  z /= norm;
  w /= norm;
  double roll = 0.0, pitch = 0.0, yaw = 0.0;
  tf2::Matrix3x3(tf2::Quaternion(x, y, z, w)).getRPY(roll, pitch, yaw);
  return wrapAngle(yaw);
}

geometry_msgs::Quaternion quaternionFromYaw(double yaw)
{
  geometry_msgs::Quaternion q;
  q.z = std::sin(yaw / 2.0);
  q.w = std::cos(yaw / 2.0);
  return q;
}

Pose2D toPose2D(const geometry_msgs::Pose& pose)
{
  return {pose.position.x, pose.position.y, yawFromQuaternion(pose.orientation)};
}

Pose2D toPose2D(const geometry_msgs::Transform& transform)
{
  return {transform.translation.x, transform.translation.y, yawFromQuaternion(transform.rotation)};
}

geometry_msgs::Pose toPoseMsg(const Pose2D& pose)
{
  geometry_msgs::Pose msg;
  msg.position.x = pose.x;
  msg.position.y = pose.y;
  msg.orientation = quaternionFromYaw(pose.theta);
  return msg;
}

geometry_msgs::Transform toTransformMsg(const Pose2D& pose)
{
  geometry_msgs::Transform msg;
  msg.translation.x = pose.x;
  msg.translation.y = pose.y;
  msg.rotation = quaternionFromYaw(pose.theta);
  return msg;
}

Twist2D toTwist2D(const geometry_msgs::Twist& twist)
{
  return {twist.linear.x, twist.angular.z};
}

geometry_msgs::Twist toTwistMsg(const Twist2D& twist)
{
  geometry_msgs::Twist msg;
  msg.linear.x = twist.v;
  msg.angular.z = twist.omega;
  return msg;
}

OccupancyGrid fromMsg(const nav_msgs::OccupancyGrid& msg)
{
  // Every size, the resolution and the origin are checked before the grid is allocated: a
  // message claiming 2^31 x 2^31 cells must cost nothing but this refusal.
  const Pose2D origin = toPose2D(msg.info.origin);
  const std::string error = gridGeometryError(msg.info.width, msg.info.height, msg.info.resolution,
                                              origin, msg.data.size());
  if (!error.empty())
    throw std::invalid_argument("OccupancyGrid message: " + error);
  OccupancyGrid grid(static_cast<int>(msg.info.width), static_cast<int>(msg.info.height),
                     msg.info.resolution, origin);
  grid.data().assign(msg.data.begin(), msg.data.end());
  return grid;
}

nav_msgs::OccupancyGrid toMsg(const OccupancyGrid& grid, const std::string& frame_id,
                              const ros::Time& stamp)
{
  nav_msgs::OccupancyGrid msg;
  msg.header.frame_id = frame_id;
  msg.header.stamp = stamp;
  msg.info.map_load_time = stamp;
  msg.info.resolution = static_cast<float>(grid.resolution());
  msg.info.width = static_cast<std::uint32_t>(grid.width());
  msg.info.height = static_cast<std::uint32_t>(grid.height());
  msg.info.origin = toPoseMsg(grid.origin());
  msg.data.assign(grid.data().begin(), grid.data().end());
  return msg;
}

bool isFinite(const geometry_msgs::Twist& twist)
{
  return std::isfinite(twist.linear.x) && std::isfinite(twist.linear.y) &&
         std::isfinite(twist.linear.z) && std::isfinite(twist.angular.x) &&
         std::isfinite(twist.angular.y) && std::isfinite(twist.angular.z);
}

geometry_msgs::Point toPointMsg(double x, double y)
{
  geometry_msgs::Point p;
  p.x = x;
  p.y = y;
  return p;
}

std_msgs::ColorRGBA colorMsg(float r, float g, float b, float a)
{
  std_msgs::ColorRGBA c;
  c.r = r;
  c.g = g;
  c.b = b;
  c.a = a;
  return c;
}

visualization_msgs::Marker pointsMarker(const std::string& frame_id, const ros::Time& stamp,
                                        const std::string& ns, double size,
                                        const std_msgs::ColorRGBA& color)
{
  visualization_msgs::Marker marker;
  marker.header.frame_id = frame_id;
  marker.header.stamp = stamp;
  marker.ns = ns;
  marker.type = visualization_msgs::Marker::POINTS;
  marker.action = visualization_msgs::Marker::ADD;
  marker.pose.orientation.w = 1.0;
  marker.scale.x = marker.scale.y = size;
  marker.color = color;
  return marker;
}

}  // namespace diff_drive_nav
