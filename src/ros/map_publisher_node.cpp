#include "diff_drive_nav/ros/map_publisher_node.h"

#include <nav_msgs/MapMetaData.h>
#include <nav_msgs/OccupancyGrid.h>

#include "diff_drive_nav/ros/conversions.h"

namespace diff_drive_nav
{
MapPublisherNode::MapPublisherNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh)
{
  MapPublisherParams params;
  private_nh.param("map_file", params.map_file, params.map_file);
  private_nh.param("frame_id", params.frame_id, params.frame_id);
  params.validate();

  const OccupancyGrid grid = loadAnyMap(params.map_file);
  map_.map = toMsg(grid, params.frame_id, ros::Time::now());
  ROS_INFO("map_publisher: %s: %d x %d cells at %.3f m/cell, origin (%.3f, %.3f, %.3f), frame %s",
           params.map_file.c_str(), grid.width(), grid.height(), grid.resolution(), grid.origin().x,
           grid.origin().y, grid.origin().theta, params.frame_id.c_str());
  const std::string problem = mapContentProblem(grid);
  if (!problem.empty())
    ROS_WARN("map_publisher: %s: %s", params.map_file.c_str(), problem.c_str());

  map_publisher_ = nh.advertise<nav_msgs::OccupancyGrid>("map", 1, true);
  metadata_publisher_ = nh.advertise<nav_msgs::MapMetaData>("map_metadata", 1, true);
  map_service_ = nh.advertiseService("static_map", &MapPublisherNode::serveMap, this);
  metadata_publisher_.publish(map_.map.info);
  map_publisher_.publish(map_.map);
}

bool MapPublisherNode::serveMap(nav_msgs::GetMap::Request& /*request*/,
                                nav_msgs::GetMap::Response& response)
{
  response = map_;
  return true;
}

}  // namespace diff_drive_nav
