/// \file
/// The one place where core types meet ROS messages.
#pragma once

#include <geometry_msgs/Pose.h>
#include <geometry_msgs/Transform.h>
#include <geometry_msgs/Twist.h>

#include "diff_drive_nav/core/types.h"

namespace diff_drive_nav
{
/// Yaw of a quaternion message [rad], in (-pi, pi].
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

/// True when every component of the message is finite (a NaN or inf command is dropped).
bool isFinite(const geometry_msgs::Twist& twist);

}  // namespace diff_drive_nav
