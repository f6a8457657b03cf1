#include "diff_drive_nav/ros/parameters.h"

#include <sstream>

namespace diff_drive_nav
{
RobotParams loadRobotParams(const ros::NodeHandle& nh, const ros::NodeHandle& private_nh)
{
  const RobotParams defaults;
  RobotParams params;
  params.wheel_radius = readParam(nh, private_nh, "wheel_radius", defaults.wheel_radius);
  params.wheel_separation =
      readParam(nh, private_nh, "wheel_separation", defaults.wheel_separation);
  params.robot_radius = readParam(nh, private_nh, "robot_radius", defaults.robot_radius);
  params.max_linear_speed =
      readParam(nh, private_nh, "max_linear_speed", defaults.max_linear_speed);
  params.max_angular_speed =
      readParam(nh, private_nh, "max_angular_speed", defaults.max_angular_speed);
  params.max_wheel_speed = readParam(nh, private_nh, "max_wheel_speed", defaults.max_wheel_speed);
  params.validate();
  return params;
}

std::string describe(const RobotParams& params)
{
  std::ostringstream text;
  text << "wheel_radius=" << params.wheel_radius
       << " m, wheel_separation=" << params.wheel_separation
       << " m, robot_radius=" << params.robot_radius
       << " m, max_linear_speed=" << params.max_linear_speed
       << " m/s, max_angular_speed=" << params.max_angular_speed
       << " rad/s, max_wheel_speed=" << params.max_wheel_speed << " rad/s";
  return text.str();
}

}  // namespace diff_drive_nav
