/// \file
/// The one place where core types meet ROS messages.
#pragma once

#include <geometry_msgs/Point.h>
#include <geometry_msgs/Pose.h>
#include <geometry_msgs/Transform.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/OccupancyGrid.h>
#include <std_msgs/ColorRGBA.h>
#include <visualization_msgs/Marker.h>

#include <string>

#include "diff_drive_nav/core/occupancy_grid.h"
#include "diff_drive_nav/core/types.h"

namespace diff_drive_nav
{
/// Yaw of a quaternion message [rad], in (-pi, pi], after normalising it (any scale of a
/// valid rotation gives its yaw); NaN when a component is not finite or all are zero.
double yawFromQuaternion(const geometry_msgs::Quaternion& q);

/// A quaternion that rotates by yaw about z.
geometry_msgs::Quaternion quaternionFromYaw(double yaw);

/// Planar pose (x, y, yaw) of a 3D pose; z, roll and pitch are dropped.
Pose2D toPose2D(const geometry_msgs::Pose& pose);

/// Planar pose (x, y, yaw) of a transform.
Pose2D toPose2D(const geometry_msgs::Transform& transform);

/// 3D pose at z = 0 from a planar pose.
geometry_msgs::Pose toPoseMsg(const Pose2D& pose);

/// Transform at z = 0 from a planar pose.
geometry_msgs::Transform toTransformMsg(const Pose2D& pose);

/// Body twist (linear.x, angular.z) of a Twist message; other components are dropped.
Twist2D toTwist2D(const geometry_msgs::Twist& twist);

/// Twist message with linear.x = v and angular.z = omega.
geometry_msgs::Twist toTwistMsg(const Twist2D& twist);

/// Core grid from a message (origin reduced to x, y, yaw).
/// \throws std::invalid_argument naming the fault (gridGeometryError: empty, more than
///         kMaxGridCells, data length, resolution, origin) before anything is allocated
OccupancyGrid fromMsg(const nav_msgs::OccupancyGrid& msg);

/// Message from a core grid, in the given frame and with the given stamp.
nav_msgs::OccupancyGrid toMsg(const OccupancyGrid& grid, const std::string& frame_id,
                              const ros::Time& stamp);

/// True when every component of the message is finite (a NaN or inf command is dropped).
bool isFinite(const geometry_msgs::Twist& twist);

/// Point message (x, y, 0), as rviz markers take their vertices.
geometry_msgs::Point toPointMsg(double x, double y);

/// Colour message of a marker (components in [0, 1]; a is the opacity).
std_msgs::ColorRGBA colorMsg(float r, float g, float b, float a);

/// An rviz POINTS marker (action ADD, identity pose, no points yet) of square points size
/// wide [m] in the given colour, frame and namespace.
visualization_msgs::Marker pointsMarker(const std::string& frame_id, const ros::Time& stamp,
                                        const std::string& ns, double size,
                                        const std_msgs::ColorRGBA& color);

}  // namespace diff_drive_nav
