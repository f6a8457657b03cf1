/// \file
/// The simulator's unplanned obstacles as ROS messages: visualization_msgs markers in both
/// directions (a user adds, moves and removes obstacles by publishing markers, and rviz draws
/// the ones present), and the optional list in the simulator's parameters.
#pragma once

#include <ros/time.h>
#include <visualization_msgs/MarkerArray.h>
#include <xmlrpcpp/XmlRpcValue.h>

#include <string>
#include <vector>

#include "diff_drive_nav/core/obstacles.h"

namespace diff_drive_nav
{
/// Height of the drawn obstacles [m] (the plane has none; rviz needs one).
constexpr double kObstacleMarkerHeight = 0.4;

/// The obstacle a marker describes: CYLINDER -> circle of radius scale.x / 2, CUBE -> box of
/// scale.x x scale.y turned by the yaw of pose.orientation. Named by the marker's ns (one obstacle
/// per namespace; the marker id is not part of the name). The pose must be in the map frame.
/// \throws std::invalid_argument for another marker type or an invalid size
Obstacle obstacleFromMarker(const visualization_msgs::Marker& marker);

/// Applies the markers in order: ADD (or MODIFY) adds or moves the obstacle named by ns,
/// DELETE removes it, DELETEALL removes every obstacle.
/// \param map_frame  Frame the markers must be in (an empty frame_id counts as it)
/// \throws std::invalid_argument on the first bad marker (the earlier ones are applied)
void applyObstacleMarkers(const visualization_msgs::MarkerArray& markers,
                          const std::string& map_frame, ObstacleSet& obstacles);

/// The obstacles as markers for rviz: one DELETEALL first (so removed ones disappear), then one
/// marker per obstacle (ns = its name, id 0), as obstacleFromMarker reads them back.
visualization_msgs::MarkerArray toObstacleMarkers(const ObstacleSet& obstacles,
                                                  const std::string& map_frame,
                                                  const ros::Time& stamp);

/// The list parameter ~obstacles: entries {name, shape: circle | box, x, y, yaw, radius, length,
/// width} (yaw, radius, length and width as the shape needs them) [m, rad].
/// \throws std::invalid_argument naming the entry and the key that is missing or wrong
std::vector<Obstacle> obstaclesFromParam(XmlRpc::XmlRpcValue& list);

}  // namespace diff_drive_nav
