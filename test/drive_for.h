/// \file
/// Driving a robot in a rostest: a constant cmd_vel stream for a stretch of (simulated) time.
#pragma once

#include <geometry_msgs/Twist.h>
#include <ros/ros.h>

namespace diff_drive_nav
{
/// Publishes (v [m/s], omega [rad/s]) on publisher at 20 Hz of ROS time for duration [s of ROS
/// time], so it follows /clock under use_sim_time.
inline void driveFor(const ros::Publisher& publisher, double v, double omega, double duration)
{
  geometry_msgs::Twist twist;
  twist.linear.x = v;
  twist.angular.z = omega;
  const ros::Time end = ros::Time::now() + ros::Duration(duration);
  ros::Rate rate(20.0);
  while (ros::ok() && ros::Time::now() < end)
  {
    publisher.publish(twist);
    rate.sleep();
  }
}

}  // namespace diff_drive_nav
