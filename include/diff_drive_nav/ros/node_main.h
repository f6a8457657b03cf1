/// \file
/// The main() every node shares: init, construct the node class (which loads and validates its
/// parameters), spin; a bad parameter or input file ends the node with a fatal log naming it and
/// a non-zero exit status instead of a half-working node.
#pragma once

#include <ros/ros.h>

#include <exception>
#include <string>

#include "diff_drive_nav/ros/logging.h"

namespace diff_drive_nav
{
/// Runs Node(nh, private_nh) until shutdown.
/// \return 0 after a normal shutdown, 1 when the constructor threw
template <typename Node>
int runNode(int argc, char** argv, const std::string& default_name)
{
  ros::init(argc, argv, default_name);
  ros::NodeHandle nh;
  ros::NodeHandle private_nh("~");
  try
  {
    Node node(nh, private_nh);
    ros::spin();
  }
  catch (const std::exception& error)
  {
    ROS_FATAL("%s: %s", nodeName(), error.what());
    return 1;
  }
  return 0;
}

}  // namespace diff_drive_nav
