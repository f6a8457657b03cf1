#include "diff_drive_nav/ros/map_publisher_node.h"

#include <nav_msgs/MapMetaData.h>
#include <nav_msgs/OccupancyGrid.h>

#include "diff_drive_nav/ros/conversions.h"
#include "diff_drive_nav/ros/logging.h"
#include "diff_drive_nav/ros/parameters.h"

namespace diff_drive_nav
{
namespace
{
constexpr char kLogName[] = "map_publisher";
}  // namespace

MapPublisherNode::MapPublisherNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh)
{
  ParameterReader reader(nh, private_nh);
  MapPublisherParams params;
  reader.read("map_file", params.map_file);
  reader.read("frame_id", params.frame_id);
  params.validate();
  reader.log(kLogName);

  const OccupancyGrid grid = loadAnyMap(params.map_file);
  map_.map = toMsg(grid, params.frame_id, ros::Time::now());
  ROS_INFO_NAMED(
      kLogName, "%s: %s: %d x %d cells at %.3f m/cell, origin (%.3f, %.3f, %.3f), frame %s",
      nodeName(), params.map_file.c_str(), grid.width(), grid.height(), grid.resolution(),
      grid.origin().x, grid.origin().y, grid.origin().theta, params.frame_id.c_str());
  const std::string problem = mapContentProblem(grid);
  if (!problem.empty())
    ROS_WARN_NAMED(kLogName, "%s: %s: %s", nodeName(), params.map_file.c_str(), problem.c_str());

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
