/// \file
/// Parameter reading shared by the nodes.
#pragma once

#include <ros/node_handle.h>

#include <string>

#include "diff_drive_nav/core/robot_params.h"

namespace diff_drive_nav
{
/// Reads a parameter: the private ~name wins over the node-namespace name; neither -> fallback.
/// This is how the shared config/robot.yaml (loaded in the launch namespace) is read, with a
/// per-node override possible.
template <typename T>
T readParam(const ros::NodeHandle& nh, const ros::NodeHandle& private_nh, const std::string& name,
            const T& fallback)
{
  T value = fallback;
  if (!private_nh.getParam(name, value))
    nh.param(name, value, fallback);
  return value;
}

/// Reads the robot parameters (config/robot.yaml, CONTRACT.md) and validates them.
/// \throws std::invalid_argument naming the parameter that breaks its rule
RobotParams loadRobotParams(const ros::NodeHandle& nh, const ros::NodeHandle& private_nh);

/// One log line with every robot parameter in use.
std::string describe(const RobotParams& params);

}  // namespace diff_drive_nav
