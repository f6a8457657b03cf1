#include "diff_drive_nav/ros/parameters.h"

#include <ros/console.h>

#include "diff_drive_nav/ros/logging.h"

namespace diff_drive_nav
{
ParameterReader::ParameterReader(const ros::NodeHandle& nh, const ros::NodeHandle& private_nh)
    : nh_(nh), private_nh_(private_nh)
{
}

const RobotParams& ParameterReader::robot()
{
  if (robot_read_)
    return robot_;
  RobotParams params;
  readShared("wheel_radius", params.wheel_radius, "m");
  readShared("wheel_separation", params.wheel_separation, "m");
  readShared("robot_radius", params.robot_radius, "m");
  readShared("max_linear_speed", params.max_linear_speed, "m/s");
  readShared("max_angular_speed", params.max_angular_speed, "rad/s");
  readShared("max_wheel_speed", params.max_wheel_speed, "rad/s");
  params.validate();
  robot_ = params;
  robot_read_ = true;
  return robot_;
}

std::string ParameterReader::summary() const
{
  std::string text;
  for (const std::string& entry : entries_)
    text += (text.empty() ? "" : ", ") + entry;
  return text;
}

void ParameterReader::log(const std::string& log_name) const
{
  ROS_INFO_NAMED(log_name, "%s: parameters: %s", nodeName(), summary().c_str());
}

}  // namespace diff_drive_nav
