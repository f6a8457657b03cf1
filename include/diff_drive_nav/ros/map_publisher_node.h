/// \file
/// The map_publisher node: loads a map_server map once and offers it as the latched /map and
/// /map_metadata and the /static_map service (the interface of map_server).
#pragma once

#include <nav_msgs/GetMap.h>
#include <ros/ros.h>

#include "diff_drive_nav/io/map_loader.h"

namespace diff_drive_nav
{
class MapPublisherNode
{
public:
  /// Reads ~map_file and ~frame_id, loads the map and only then advertises, so a bad file
  /// publishes nothing.
  /// \throws std::invalid_argument naming the parameter, or the file and the field
  MapPublisherNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh);

private:
  bool serveMap(nav_msgs::GetMap::Request& request, nav_msgs::GetMap::Response& response);

  nav_msgs::GetMap::Response map_;
  ros::Publisher map_publisher_;
  ros::Publisher metadata_publisher_;
  ros::ServiceServer map_service_;
};

}  // namespace diff_drive_nav
