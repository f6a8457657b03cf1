#include "diff_drive_nav/ros/explorer_node.h"

#include <std_msgs/String.h>
#include <visualization_msgs/MarkerArray.h>

#include <cmath>
#include <sstream>

#include "diff_drive_nav/SaveMap.h"
#include "diff_drive_nav/core/corner_check.h"
#include "diff_drive_nav/core/inflation.h"
#include "diff_drive_nav/ros/conversions.h"
#include "diff_drive_nav/ros/logging.h"

namespace diff_drive_nav
{
namespace
{
constexpr char kLogName[] = "explorer";
/// How long the explorer waits for the move_base action server per timer tick [s].
constexpr double kServerWait = 0.05;
/// Marker sizes in rviz [m].
constexpr double kCellMarkerSize = 0.05;
constexpr double kTargetMarkerSize = 0.25;

}  // namespace

ExplorerParams loadExplorerParams(ParameterReader& reader)
{
  ExplorerParams p;
  reader.read("occupied_threshold", p.frontier.occupied_threshold);
  reader.read("min_frontier_size", p.frontier.min_frontier_size, "cells");
  reader.read("blacklist_radius", p.frontier.blacklist_radius, "m");
  reader.read("global_frame", p.global_frame);
  reader.read("robot_frame", p.robot_frame);
  reader.read("target_clearance", p.target_clearance, "m");
  reader.read("escape_radius", p.escape_radius, "m");
  reader.read("target_reach", p.target_reach, "m");
  reader.read("goal_timeout", p.goal_timeout, "s");
  reader.read("update_period", p.update_period, "s");
  reader.read("return_to_start", p.return_to_start);
  reader.read("save_map", p.save_map);
  reader.read("save_map_service", p.save_map_service);
  reader.read("inflated_map_topic", p.inflated_map_topic);
  reader.read("map_file", p.map_file);
  p.validate();
  reader.log(kLogName);
  return p;
}

namespace
{
ExplorerParams readExplorerParams(const ros::NodeHandle& nh, const ros::NodeHandle& private_nh)
{
  ParameterReader reader(nh, private_nh);
  return loadExplorerParams(reader);
}
}  // namespace

ExplorerNode::ExplorerNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh)
    : params_(readExplorerParams(nh, private_nh)),
      tf_listener_(tf_buffer_),
      client_(nh, "move_base", true)
{
  params_.save_map_service = nh.resolveName(params_.save_map_service);
  markers_publisher_ = private_nh.advertise<visualization_msgs::MarkerArray>("frontiers", 1, true);
  state_publisher_ = private_nh.advertise<std_msgs::String>("state", 1, true);
  map_subscriber_ = nh.subscribe("map", 1, &ExplorerNode::onMap, this);
  planner_map_subscriber_ = nh.subscribe<nav_msgs::OccupancyGrid>(
      params_.inflated_map_topic, 1,
      [this](const nav_msgs::OccupancyGrid::ConstPtr&) { planner_has_map_ = true; });
  publishState("waiting");
  timer_ = nh.createTimer(ros::Duration(params_.update_period), &ExplorerNode::onTimer, this);
}

void ExplorerNode::onMap(const nav_msgs::OccupancyGrid::ConstPtr& map)
{
  try
  {
    OccupancyGrid grid = fromMsg(*map);
    InflationParams inflation;
    inflation.robot_radius = params_.target_clearance;
    inflation.safety_margin = 0.0;
    inflation.allow_unknown = true;  // frontier cells border unknown ones
    inflation.occupied_threshold = params_.frontier.occupied_threshold;
    inflated_ = inflate(grid, inflation);
    // Targets keep the clearance from unknown cells too: they may be walls once seen, and a
    // goal next to one puts the robot into its inflation (its next trajectory starts there).
    inflation.allow_unknown = false;
    clear_ = inflate(grid, inflation);
    map_ = std::move(grid);
    frontiers_stale_ = true;
  }
  catch (const std::invalid_argument& error)
  {
    ROS_WARN_THROTTLE_NAMED(kWarningPeriod, kLogName, "%s: map on %s refused, %s: %s", nodeName(),
                            map_subscriber_.getTopic().c_str(),
                            map_ ? "keeping the previous one" : "still no map", error.what());
    return;
  }
  // At once, not at the next tick: a map that closes the target (seen, or now next to a wall)
  // gets the next goal out before the server gives up on this one and brakes.
  Pose2D robot;
  if (stage_ == Stage::kExploring && goal_active_ && robotPose(robot))
  {
    frontiers_ = findFrontiers(*map_, params_.frontier);
    frontiers_stale_ = false;
    publishMarkers();
    explore(robot);
  }
}

bool ExplorerNode::robotPose(Pose2D& pose) const
{
  try
  {
    pose =
        toPose2D(tf_buffer_.lookupTransform(params_.global_frame, params_.robot_frame, ros::Time(0))
                     .transform);
    return true;
  }
  catch (const tf2::TransformException& error)
  {
    ROS_WARN_THROTTLE_NAMED(kSlowWarningPeriod, kLogName, "%s: no pose of %s in %s yet: %s",
                            nodeName(), params_.robot_frame.c_str(), params_.global_frame.c_str(),
                            error.what());
    return false;
  }
}

void ExplorerNode::publishState(const std::string& state)
{
  if (state == state_text_)
    return;
  state_text_ = state;
  ROS_INFO_NAMED(kLogName, "%s: %s", nodeName(), state.c_str());
  std_msgs::String msg;
  msg.data = state;
  state_publisher_.publish(msg);
}

void ExplorerNode::onTimer(const ros::TimerEvent& /*event*/)
{
  if (stage_ == Stage::kDone)
    return;
  if (!map_)
  {
    publishState("waiting: no map on " + map_subscriber_.getTopic() + " yet");
    return;
  }
  Pose2D robot;
  if (!robotPose(robot))
  {
    publishState("waiting: no pose of " + params_.robot_frame + " in " + params_.global_frame);
    return;
  }
  if (!client_.waitForServer(ros::Duration(kServerWait)))
  {
    publishState("waiting: no move_base action server");
    return;
  }
  if (!planner_has_map_)
  {
    // A start-up under load once kept the planner's map back for 20 s: every goal was aborted
    // ("the planner has no map yet"), every frontier blacklisted, and the exploration "done".
    publishState("waiting: the planner has no map yet (nothing on " +
                 planner_map_subscriber_.getTopic() + ")");
    return;
  }
  if (!start_)
  {
    start_ = robot;
    started_ = ros::Time::now();
    ROS_INFO_NAMED(kLogName, "%s: start at (%.2f, %.2f, %.2f)", nodeName(), robot.x, robot.y,
                   robot.theta);
  }
  if (stage_ == Stage::kWaiting)
    stage_ = Stage::kExploring;
  if (frontiers_stale_)
  {
    frontiers_ = findFrontiers(*map_, params_.frontier);
    frontiers_stale_ = false;
    publishMarkers();
  }
  switch (stage_)
  {
    case Stage::kExploring:
      explore(robot);
      break;
    case Stage::kSaving:
      saveMap();
      break;
    default:
      break;
  }
}

void ExplorerNode::explore(const Pose2D& robot)
{
  if (goal_active_)
  {
    if ((ros::Time::now() - goal_sent_).toSec() > params_.goal_timeout)
    {
      ROS_WARN_NAMED(kLogName,
                     "%s: frontier (%.2f, %.2f) not reached within goal_timeout = %g s: "
                     "blacklisted",
                     nodeName(), target_.x(), target_.y(), params_.goal_timeout);
      client_.cancelGoal();
      goal_active_ = false;
      blacklist_.push_back(target_frontier_);
      ++failed_;
    }
    else if (!isFree(*clear_, target_))
    {
      ROS_INFO_NAMED(kLogName,
                     "%s: the target (%.2f, %.2f) of the frontier (%.2f, %.2f) is too near "
                     "a wall now: blacklisted, on to the next one",
                     nodeName(), target_.x(), target_.y(), target_frontier_.x(),
                     target_frontier_.y());
      blacklist_.push_back(target_frontier_);
      ++closed_;
    }
    else if (frontierNear(frontiers_, *map_, target_frontier_, params_.target_reach))
      return;  // still open: drive on
    else
    {
      ROS_INFO_NAMED(kLogName, "%s: frontier (%.2f, %.2f) seen: on to the next one", nodeName(),
                     target_frontier_.x(), target_frontier_.y());
      ++closed_;
    }
  }
  const Eigen::Vector2d from(robot.x, robot.y);
  const std::vector<double> distances =
      reachableDistances(*inflated_, from, params_.escape_radius, &*map_);
  const std::optional<FrontierTarget> target =
      chooseFrontier(frontiers_, *inflated_, distances, blacklist_, params_.frontier, &*clear_,
                     approachRadius(params_.target_clearance, map_->resolution()));
  if (target)
  {
    std::ostringstream text;
    text << "exploring: " << frontiers_.size() << " frontiers, " << reached_ << " reached, "
         << closed_ << " seen on the way, " << failed_ << " failed";
    publishState(text.str());
    ROS_INFO_NAMED(kLogName,
                   "%s: to (%.2f, %.2f), %.2f m away, for the frontier at (%.2f, %.2f) "
                   "(%zu cells)",
                   nodeName(), target->point.x(), target->point.y(), target->distance,
                   target->frontier_point.x(), target->frontier_point.y(),
                   frontiers_[target->frontier].cells.size());
    target_frontier_ = target->frontier_point;
    const Eigen::Vector2d heading = target->point - from;
    sendGoal(target->point,
             heading.norm() > 1e-6 ? std::atan2(heading.y(), heading.x()) : robot.theta);
    publishMarkers();
    return;
  }
  // Nothing left to explore (a goal still driving towards a closed frontier is replaced).
  ROS_INFO_NAMED(
      kLogName, "%s: no reachable frontier left (%zu found, %zu blacklisted) after %.1f s",
      nodeName(), frontiers_.size(), blacklist_.size(), (ros::Time::now() - started_).toSec());
  publishMarkers();
  if (params_.return_to_start)
  {
    stage_ = Stage::kReturning;
    publishState("returning");
    sendGoal(Eigen::Vector2d(start_->x, start_->y), start_->theta);
    return;
  }
  if (goal_active_)
    client_.cancelGoal();
  goal_active_ = false;
  stage_ = Stage::kSaving;
}

void ExplorerNode::sendGoal(const Eigen::Vector2d& target, double yaw)
{
  move_base_msgs::MoveBaseGoal goal;
  goal.target_pose.header.frame_id = params_.global_frame;
  goal.target_pose.header.stamp = ros::Time::now();
  goal.target_pose.pose.position.x = target.x();
  goal.target_pose.pose.position.y = target.y();
  goal.target_pose.pose.orientation = quaternionFromYaw(yaw);
  target_ = target;
  goal_sent_ = ros::Time::now();
  goal_active_ = true;
  const unsigned id = ++goal_id_;
  client_.sendGoal(
      goal, [this, id](const actionlib::SimpleClientGoalState& state,
                       const move_base_msgs::MoveBaseResultConstPtr&) { onGoalDone(id, state); });
}

void ExplorerNode::onGoalDone(unsigned goal_id, const actionlib::SimpleClientGoalState& state)
{
  if (goal_id != goal_id_)
    return;  // a goal replaced by a newer one
  goal_active_ = false;
  const bool reached = state == actionlib::SimpleClientGoalState::SUCCEEDED;
  if (stage_ == Stage::kReturning)
  {
    return_result_ = reached ? "returned to the start"
                             : "the return to the start failed (" + state.toString() + ": " +
                                   state.getText() + ")";
    ROS_INFO_NAMED(kLogName, "%s: %s", nodeName(), return_result_.c_str());
    stage_ = Stage::kSaving;
    return;
  }
  if (stage_ != Stage::kExploring)
    return;
  // Reached or not, the target is not tried again: what is left of its frontier (a shadow
  // the laser cannot see into from there) would be driven to forever.
  blacklist_.push_back(target_frontier_);
  if (reached)
    ++reached_;
  else
  {
    ++failed_;
    ROS_WARN_NAMED(kLogName, "%s: frontier (%.2f, %.2f) not reached (%s: %s): blacklisted",
                   nodeName(), target_.x(), target_.y(), state.toString().c_str(),
                   state.getText().c_str());
  }
}

void ExplorerNode::saveMap()
{
  std::ostringstream text;
  text << "done: " << reached_ << " frontiers reached, " << closed_ << " seen on the way, "
       << failed_ << " failed, " << (ros::Time::now() - started_).toSec() << " s";
  if (!return_result_.empty())
    text << ", " << return_result_;
  if (params_.save_map)
  {
    SaveMap srv;
    srv.request.name = params_.map_file;
    publishState("saving");
    if (!ros::service::waitForService(params_.save_map_service, ros::Duration(5.0)) ||
        !ros::service::call(params_.save_map_service, srv))
    {
      stage_ = Stage::kDone;
      publishState("failed: " + params_.save_map_service + " not available: map not saved (" +
                   text.str() + ")");
      return;
    }
    if (!srv.response.success)
    {
      stage_ = Stage::kDone;
      publishState("failed: the map was not saved: " + srv.response.message + " (" + text.str() +
                   ")");
      return;
    }
    text << ", map saved: " << srv.response.yaml_file;
  }
  stage_ = Stage::kDone;
  publishState(text.str());
}

void ExplorerNode::publishMarkers()
{
  if (!map_)
    return;
  visualization_msgs::Marker cells =
      pointsMarker(params_.global_frame, ros::Time::now(), "frontiers", kCellMarkerSize,
                   colorMsg(0.1f, 0.8f, 0.2f, 0.9f));
  for (const Frontier& frontier : frontiers_)
    for (const CellIndex& cell : frontier.cells)
    {
      double x = 0.0, y = 0.0;
      map_->cellCenter(cell, x, y);
      cells.points.push_back(toPointMsg(x, y));
    }
  cells.action =
      cells.points.empty() ? visualization_msgs::Marker::DELETE : visualization_msgs::Marker::ADD;

  visualization_msgs::Marker blacklist = cells;
  blacklist.ns = "blacklist";
  blacklist.scale.x = blacklist.scale.y = 2.0 * kCellMarkerSize;
  blacklist.color = colorMsg(0.9f, 0.1f, 0.1f, 0.9f);
  blacklist.points.clear();
  for (const Eigen::Vector2d& p : blacklist_)
    blacklist.points.push_back(toPointMsg(p.x(), p.y()));
  blacklist.action = blacklist.points.empty() ? visualization_msgs::Marker::DELETE
                                              : visualization_msgs::Marker::ADD;

  visualization_msgs::Marker target = cells;
  target.ns = "target";
  target.type = visualization_msgs::Marker::SPHERE;
  target.points.clear();
  target.scale.x = target.scale.y = target.scale.z = kTargetMarkerSize;
  target.color = colorMsg(1.0f, 0.8f, 0.0f, 0.8f);
  target.pose.position = toPointMsg(target_.x(), target_.y());
  target.action = goal_active_ && stage_ == Stage::kExploring ? visualization_msgs::Marker::ADD
                                                              : visualization_msgs::Marker::DELETE;

  visualization_msgs::MarkerArray markers;
  markers.markers = {cells, blacklist, target};
  markers_publisher_.publish(markers);
}

}  // namespace diff_drive_nav
