#include "diff_drive_nav/ros/obstacle_markers.h"

#include <stdexcept>

#include "diff_drive_nav/ros/conversions.h"

namespace diff_drive_nav
{
namespace
{
/// Orange, half transparent: unplanned obstacles stand out from the grey map.
void colourObstacle(visualization_msgs::Marker& marker)
{
  marker.color.r = 1.0;
  marker.color.g = 0.45;
  marker.color.b = 0.0;
  marker.color.a = 0.8;
}

double number(XmlRpc::XmlRpcValue& value, const std::string& where)
{
  if (value.getType() == XmlRpc::XmlRpcValue::TypeInt)
    return static_cast<int>(value);
  if (value.getType() == XmlRpc::XmlRpcValue::TypeDouble)
    return static_cast<double>(value);
  throw std::invalid_argument(where + ": must be a number");
}

double member(XmlRpc::XmlRpcValue& entry, const std::string& key, const std::string& where,
              bool required, double fallback = 0.0)
{
  if (!entry.hasMember(key))
  {
    if (required)
      throw std::invalid_argument(where + ": missing key '" + key + "'");
    return fallback;
  }
  return number(entry[key], where + "." + key);
}
}  // namespace

Obstacle obstacleFromMarker(const visualization_msgs::Marker& marker)
{
  const Pose2D pose = toPose2D(marker.pose);
  Obstacle obstacle;
  if (marker.type == visualization_msgs::Marker::CYLINDER)
    obstacle = Obstacle::circle(marker.ns, pose.x, pose.y, marker.scale.x / 2.0);
  else if (marker.type == visualization_msgs::Marker::CUBE)
    obstacle = Obstacle::box(marker.ns, pose, marker.scale.x, marker.scale.y);
  else
    throw std::invalid_argument("obstacle marker '" + marker.ns +
                                "': type must be CYLINDER (circle) or CUBE (box)");
  obstacle.validate();
  return obstacle;
}

void applyObstacleMarkers(const visualization_msgs::MarkerArray& markers,
                          const std::string& map_frame, ObstacleSet& obstacles)
{
  for (const visualization_msgs::Marker& marker : markers.markers)
  {
    switch (marker.action)
    {
      case visualization_msgs::Marker::ADD:  // == MODIFY
        if (!marker.header.frame_id.empty() && marker.header.frame_id != map_frame)
          throw std::invalid_argument("obstacle marker '" + marker.ns + "': frame '" +
                                      marker.header.frame_id + "' is not '" + map_frame + "'");
        obstacles.add(obstacleFromMarker(marker));
        break;
      case visualization_msgs::Marker::DELETE:
        obstacles.remove(marker.ns);
        break;
      case visualization_msgs::Marker::DELETEALL:
        obstacles.clear();
        break;
      default:
        throw std::invalid_argument("obstacle marker '" + marker.ns + "': unknown action " +
                                    std::to_string(marker.action));
    }
  }
}

visualization_msgs::MarkerArray toObstacleMarkers(const ObstacleSet& obstacles,
                                                  const std::string& map_frame,
                                                  const ros::Time& stamp)
{
  visualization_msgs::MarkerArray array;
  visualization_msgs::Marker clear;
  clear.header.frame_id = map_frame;
  clear.header.stamp = stamp;
  clear.action = visualization_msgs::Marker::DELETEALL;
  array.markers.push_back(clear);
  for (const Obstacle& obstacle : obstacles.all())
  {
    visualization_msgs::Marker marker;
    marker.header = clear.header;
    marker.ns = obstacle.id;
    marker.action = visualization_msgs::Marker::ADD;
    const bool circle = obstacle.shape == Obstacle::Shape::kCircle;
    marker.type = circle ? visualization_msgs::Marker::CYLINDER : visualization_msgs::Marker::CUBE;
    marker.pose = toPoseMsg(obstacle.pose);
    marker.pose.position.z = kObstacleMarkerHeight / 2.0;
    marker.scale.x = circle ? 2.0 * obstacle.radius : 2.0 * obstacle.half_length;
    marker.scale.y = circle ? 2.0 * obstacle.radius : 2.0 * obstacle.half_width;
    marker.scale.z = kObstacleMarkerHeight;
    colourObstacle(marker);
    array.markers.push_back(marker);
  }
  return array;
}

std::vector<Obstacle> obstaclesFromParam(XmlRpc::XmlRpcValue& list)
{
  if (list.getType() != XmlRpc::XmlRpcValue::TypeArray)
    throw std::invalid_argument("obstacles: must be a list");
  std::vector<Obstacle> obstacles;
  for (int i = 0; i < list.size(); ++i)
  {
    XmlRpc::XmlRpcValue& entry = list[i];
    const std::string where = "obstacles[" + std::to_string(i) + "]";
    if (entry.getType() != XmlRpc::XmlRpcValue::TypeStruct || !entry.hasMember("name") ||
        entry["name"].getType() != XmlRpc::XmlRpcValue::TypeString)
      throw std::invalid_argument(where + ": must be a map with a string 'name'");
    const std::string name = entry["name"];
    const std::string shape = entry.hasMember("shape") ? std::string(entry["shape"]) : "circle";
    const double x = member(entry, "x", where, true), y = member(entry, "y", where, true);
    if (shape == "circle")
      obstacles.push_back(Obstacle::circle(name, x, y, member(entry, "radius", where, true)));
    else if (shape == "box")
      obstacles.push_back(Obstacle::box(name, {x, y, member(entry, "yaw", where, false)},
                                        member(entry, "length", where, true),
                                        member(entry, "width", where, true)));
    else
      throw std::invalid_argument(where + ".shape = '" + shape + "': must be circle or box");
    obstacles.back().validate();
  }
  return obstacles;
}

}  // namespace diff_drive_nav
