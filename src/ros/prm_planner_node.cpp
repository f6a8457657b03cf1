#include "diff_drive_nav/ros/prm_planner_node.h"

#include <tf2_geometry_msgs/tf2_geometry_msgs.h>
#include <visualization_msgs/MarkerArray.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "diff_drive_nav/core/cpu_time.h"
#include "diff_drive_nav/core/exploration.h"
#include "diff_drive_nav/core/node_health.h"
#include "diff_drive_nav/ros/conversions.h"
#include "diff_drive_nav/ros/logging.h"
#include "diff_drive_nav/ros/parameters.h"

namespace diff_drive_nav
{
namespace
{
/// Marker sizes in rviz [m].
constexpr double kNodeMarkerSize = 0.04;
constexpr double kEdgeMarkerWidth = 0.008;
constexpr double kPathMarkerWidth = 0.04;
/// A start or goal beyond the map (allow_unknown) grows the grid to contain it this far inside:
/// more than the inflation radius, so the grid's border (a wall to the planner) leaves room [m].
constexpr double kUnknownMargin = 1.0;
/// Points the grid is grown for, at most (the oldest are forgotten).
constexpr std::size_t kMaxExtentPoints = 64;

constexpr char kLogName[] = "prm_planner";

double secondsSince(std::chrono::steady_clock::time_point begin)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
}

std::string formatSeconds(double seconds)
{
  char text[32];
  std::snprintf(text, sizeof(text), "%.3f", seconds);
  return text;
}

/// True when two inflations grow the same obstacles by the same clearance.
bool sameInflation(const InflationParams& a, const InflationParams& b)
{
  return a.robot_radius == b.robot_radius && a.allow_unknown == b.allow_unknown &&
         a.occupied_threshold == b.occupied_threshold && a.safety_margin == b.safety_margin &&
         a.cover_cells == b.cover_cells;
}
}  // namespace

PrmPlannerNode::PrmPlannerNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh)
    : tf_listener_(tf_buffer_)
{
  readParams(ParameterReader(nh, private_nh));

  plan_publisher_ = nh.advertise<nav_msgs::Path>("plan", 1, true);
  roadmap_publisher_ = private_nh.advertise<visualization_msgs::MarkerArray>("roadmap", 1, true);
  inflated_map_publisher_ = private_nh.advertise<nav_msgs::OccupancyGrid>("inflated_map", 1, true);
  map_subscriber_ = nh.subscribe("map", 1, &PrmPlannerNode::onMap, this);
  goal_subscriber_ = nh.subscribe("move_base_simple/goal", 1, &PrmPlannerNode::onGoal, this);
  obstacle_map_subscriber_ = nh.subscribe("obstacle_map", 1, &PrmPlannerNode::onObstacleMap, this);
  controller_state_subscriber_ = nh.subscribe<ControllerState>(
      "controller/state", 1,
      [this](const ControllerState::ConstPtr& state) { controller_state_ = *state; });
  make_plan_service_ = private_nh.advertiseService("make_plan", &PrmPlannerNode::onMakePlan, this);
  plan_path_service_ = private_nh.advertiseService("plan_path", &PrmPlannerNode::onPlanPath, this);

  reconfigure_ =
      std::make_unique<dynamic_reconfigure::Server<PlannerConfig>>(reconfigure_mutex_, private_nh);
  PlannerConfig config = PlannerConfig::__getDefault__();
  config.safety_margin = inflation_params_.safety_margin;  // start from the node's value
  reconfigure_->updateConfig(config);
  reconfigure_->setCallback([this](PlannerConfig& c, uint32_t level) { onReconfigure(c, level); });
  diagnostics_.setHardwareID("none");
  diagnostics_.add("roadmap and queries", this, &PrmPlannerNode::diagnose);
  diagnostics_timer_ =
      nh.createTimer(ros::Duration(1.0), [this](const ros::TimerEvent&) { diagnostics_.update(); });
}

void PrmPlannerNode::readParams(ParameterReader reader)
{
  reader.read("global_frame", params_.global_frame);
  reader.read("robot_frame", params_.robot_frame);
  reader.read("transform_timeout", params_.transform_timeout, "s");
  params_.validate();
  reader.read("num_samples", prm_params_.num_samples);
  reader.read("max_samples", prm_params_.max_samples);
  reader.read("max_neighbors", prm_params_.max_neighbors);
  reader.read("connection_radius", prm_params_.connection_radius, "m");
  reader.read("seed", prm_params_.seed);
  reader.read("simplify_path", prm_params_.simplify_path);
  reader.read("max_simplify_rounds", prm_params_.max_simplify_rounds);
  prm_params_.validate();
  inflation_params_.robot_radius = reader.robot().robot_radius;
  reader.read("allow_unknown", inflation_params_.allow_unknown);
  reader.read("occupied_threshold", inflation_params_.occupied_threshold);
  reader.read("safety_margin", inflation_params_.safety_margin, "m");
  reader.read("cover_cells", inflation_params_.cover_cells);
  inflation_params_.validate();
  reader.log(kLogName);
}

void PrmPlannerNode::diagnose(diagnostic_updater::DiagnosticStatusWrapper& status)
{
  PlannerHealth health;
  health.has_map = planner_ != nullptr;
  health.map_topic = map_subscriber_.getTopic();
  health.map_refused = map_refused_;
  health.has_query = has_query_;
  health.query_ok = query_ok_;
  health.query_failure = query_failure_;
  health.query_length = query_length_;
  health.query_age = has_query_ ? (ros::Time::now() - query_time_).toSec() : 0.0;
  const HealthReport report = assessPlanner(health);
  status.summary(static_cast<unsigned char>(report.level), report.message);
  status.add("roadmap nodes", planner_ ? planner_->roadmapNodes().size() : 0);
  status.add("roadmap edges", planner_ ? planner_->roadmapEdges().size() : 0);
  status.add("map", planner_ ? "received" : "none");
  status.add("map refused", map_refused_.empty() ? "no" : map_refused_);
  status.add("last query", !has_query_ ? "none" : (query_ok_ ? "plan found" : query_failure_));
  status.add("last plan length [m]", query_length_);
  status.add("last query age [s]", health.query_age);
}

void PrmPlannerNode::recordQuery(const nav_msgs::Path& path, const std::string& reason)
{
  has_query_ = true;
  query_time_ = ros::Time::now();
  query_ok_ = !path.poses.empty();
  query_failure_ = query_ok_ ? "" : (reason.empty() ? "no plan" : reason);
  if (!query_ok_)
    return;
  query_length_ = 0.0;
  for (std::size_t i = 1; i < path.poses.size(); ++i)
    query_length_ += std::hypot(path.poses[i].pose.position.x - path.poses[i - 1].pose.position.x,
                                path.poses[i].pose.position.y - path.poses[i - 1].pose.position.y);
}

void PrmPlannerNode::onReconfigure(PlannerConfig& config, uint32_t)
{
  if (config.safety_margin == inflation_params_.safety_margin)
    return;
  InflationParams candidate = inflation_params_;
  candidate.safety_margin = config.safety_margin;
  try
  {
    candidate.validate();
  }
  catch (const std::invalid_argument& error)
  {
    ROS_ERROR_NAMED(kLogName, "%s: reconfigure refused: %s; keeping safety_margin=%.3f m",
                    nodeName(), error.what(), inflation_params_.safety_margin);
    config.safety_margin = inflation_params_.safety_margin;  // reported back as current
    return;
  }
  inflation_params_ = candidate;
  ROS_INFO_NAMED(kLogName, "%s: reconfigured: safety_margin=%.3f m%s", nodeName(),
                 inflation_params_.safety_margin,
                 last_map_ ? ": re-inflating the map, rebuilding the roadmap" : "");
  if (last_map_)
    onMap(last_map_);
}

void PrmPlannerNode::onMap(const nav_msgs::OccupancyGrid::ConstPtr& map)
{
  try
  {
    // Built aside and swapped in only when it succeeded: a refused map keeps the last good one.
    const auto begin = std::chrono::steady_clock::now();
    const double cpu_begin = threadCpuSeconds();
    OccupancyGrid grid = fromMsg(*map);
    std::string grown;
    if (inflation_params_.allow_unknown && !extent_points_.empty() && grid.origin().theta == 0.0)
    {
      grid = extendToContain(grid, extent_points_, kUnknownMargin, kMaxGridCells);
      if (grid.width() != static_cast<int>(map->info.width) ||
          grid.height() != static_cast<int>(map->info.height))
        grown = " (grown to " + std::to_string(grid.width()) + " x " +
                std::to_string(grid.height()) +
                " with unknown cells for a start or goal beyond it)";
    }
    // The inflated map before the roadmap: building it may take seconds on a loaded machine,
    // and move_base checks the trajectory being driven against this map (a wall the update
    // shows gets its replan requested at once; the plan itself waits for this build, which
    // the map_stamp of the answer tells).
    const auto publish_inflated = [&](const OccupancyGrid& inflated)
    { inflated_map_publisher_.publish(toMsg(inflated, params_.global_frame, map->header.stamp)); };
    std::string roadmap_text;
    if (planner_ && sameInflation(planner_inflation_, inflation_params_))
    {
      // Each map of the mapping localizer (and each obstacle layer) changes a small part of the
      // last one: the roadmap follows the change (updateMap builds aside and keeps the planner
      // as it was when it throws).
      const MapUpdateStats stats = planner_->updateMap(grid, publish_inflated);
      roadmap_text = (stats.rebuilt ? "built in " : "updated in ") +
                     formatSeconds(secondsSince(begin)) + " s (" +
                     formatSeconds(threadCpuSeconds() - cpu_begin) + " s of CPU; " +
                     (stats.rebuilt ? "in full: " + stats.rebuild_reason
                                    : std::to_string(stats.changed_cells) + " cells changed, " +
                                          std::to_string(stats.kept_nodes) + " nodes kept, " +
                                          std::to_string(stats.removed_nodes) + " removed, " +
                                          std::to_string(stats.added_nodes) + " added") +
                     ")";
    }
    else
    {
      auto planner = std::make_unique<PrmPlanner>(grid, inflation_params_, prm_params_);
      publish_inflated(planner->inflatedMap());
      planner->buildRoadmap();
      planner_ = std::move(planner);
      planner_inflation_ = inflation_params_;
      roadmap_text = "built in " + formatSeconds(secondsSince(begin)) + " s (" +
                     formatSeconds(threadCpuSeconds() - cpu_begin) + " s of CPU)";
    }
    map_stamp_ = map->header.stamp;
    last_map_ = map;
    map_refused_.clear();
    // bench_exploration.py parses this line: "roadmap of N nodes (built|updated) in X s (Y s of
    // CPU".
    ROS_INFO_NAMED(kLogName, "%s: new map %u x %u at %.3f m%s: roadmap of %zu nodes %s", nodeName(),
                   map->info.width, map->info.height, map->info.resolution, grown.c_str(),
                   planner_->roadmapNodes().size(), roadmap_text.c_str());
  }
  catch (const std::invalid_argument& error)
  {
    ROS_ERROR_NAMED(kLogName, "%s: map on %s refused, %s: %s", nodeName(),
                    map_subscriber_.getTopic().c_str(),
                    planner_ ? "keeping the previous map" : "still no map", error.what());
    map_refused_ = error.what();
    return;
  }
  publishRoadmap(nullptr);
}

void PrmPlannerNode::onObstacleMap(const nav_msgs::OccupancyGrid::ConstPtr& map)
{
  onMap(map);
  // A layer that only lost marks (later scans saw through them, or clear_obstacles) leaves the
  // plan valid: replanning is for a new obstacle, i.e. a cell occupied now that was not.
  bool grew = obstacle_map_data_.size() != map->data.size();
  for (std::size_t i = 0; !grew && i < map->data.size(); ++i)
    grew = map->data[i] >= inflation_params_.occupied_threshold &&
           obstacle_map_data_[i] < inflation_params_.occupied_threshold;
  obstacle_map_data_ = map->data;
  if (!last_goal_ || !grew)
    return;
  ROS_INFO_NAMED(kLogName, "%s: an obstacle blocks the path: replanning the last goal around it",
                 nodeName());
  onGoal(last_goal_);
}

void PrmPlannerNode::onGoal(const geometry_msgs::PoseStamped::ConstPtr& goal)
{
  last_goal_ = goal;
  geometry_msgs::PoseStamped robot;
  robot.header.frame_id = params_.robot_frame;
  robot.pose.orientation.w = 1.0;  // the origin of base_link: the robot's pose
  const ControllerState& state = controller_state_;
  if (state.phase == "tracking" && (ros::Time::now() - state.header.stamp).toSec() <= 0.5)
  {
    // Moving along a trajectory: from the reference robot, where the new plan takes over.
    robot.header.frame_id = state.header.frame_id;
    robot.pose.position.x = state.reference_x;
    robot.pose.position.y = state.reference_y;
    robot.pose.orientation.z = std::sin(0.5 * state.reference_theta);
    robot.pose.orientation.w = std::cos(0.5 * state.reference_theta);
  }
  std::string reason;
  const nav_msgs::Path plan = planPath(robot, *goal, 0.0, &reason);
  recordQuery(plan, reason);
  plan_publisher_.publish(plan);
}

bool PrmPlannerNode::onMakePlan(nav_msgs::GetPlan::Request& request,
                                nav_msgs::GetPlan::Response& response)
{
  // As global_planner's make_plan: the plan is returned (empty on failure), not executed. With
  // tolerance > 0 a goal in the inflation moves to the nearest admissible point within it.
  std::string reason;
  response.plan = planPath(request.start, request.goal, request.tolerance, &reason);
  recordQuery(response.plan, reason);
  return true;
}

bool PrmPlannerNode::onPlanPath(PlanPath::Request& request, PlanPath::Response& response)
{
  response.plan = planPath(request.start, request.goal, 0.0, &response.reason);
  response.success = !response.plan.poses.empty();
  recordQuery(response.plan, response.reason);
  response.map_stamp = map_stamp_;
  return true;
}

bool PrmPlannerNode::toGlobalFrame(const geometry_msgs::PoseStamped& pose, Pose2D& result,
                                   std::string* reason) const
{
  if (pose.header.frame_id.empty() || pose.header.frame_id == params_.global_frame)
  {
    result = toPose2D(pose.pose);
    return true;
  }
  try
  {
    geometry_msgs::PoseStamped latest = pose;
    latest.header.stamp = ros::Time(0);  // the latest transform: poses are given "now"
    result = toPose2D(
        tf_buffer_.transform(latest, params_.global_frame, ros::Duration(params_.transform_timeout))
            .pose);
    return true;
  }
  catch (const tf2::TransformException& error)
  {
    const std::string text = "no transform " + pose.header.frame_id + " -> " +
                             params_.global_frame + ": " + error.what();
    ROS_WARN_NAMED(kLogName, "%s: no plan: %s", nodeName(), text.c_str());
    if (reason)
      *reason = text;
    return false;
  }
}

nav_msgs::Path PrmPlannerNode::planPath(const geometry_msgs::PoseStamped& start,
                                        const geometry_msgs::PoseStamped& goal,
                                        double goal_tolerance, std::string* reason)
{
  nav_msgs::Path empty;
  empty.header.frame_id = params_.global_frame;
  empty.header.stamp = ros::Time::now();
  if (!planner_)
  {
    ROS_WARN_NAMED(kLogName, "%s: no plan: no map received yet on %s", nodeName(),
                   map_subscriber_.getTopic().c_str());
    if (reason)
      *reason = "the planner has no map yet (" + map_subscriber_.getTopic() + ")";
    return empty;
  }
  Pose2D start_pose, goal_pose;
  if (!toGlobalFrame(start, start_pose, reason) || !toGlobalFrame(goal, goal_pose, reason))
    return empty;
  if (!std::isfinite(start_pose.theta) || !std::isfinite(goal_pose.theta))
  {
    ROS_WARN_NAMED(kLogName, "%s: no plan: the start or goal orientation is no valid quaternion",
                   nodeName());
    if (reason)
      *reason = "the start or goal orientation is no valid quaternion";
    return empty;
  }
  extendForQuery(start_pose, goal_pose);
  const auto begin = std::chrono::steady_clock::now();
  const PlanResult result = planner_->plan(start_pose, goal_pose, goal_tolerance);
  const double seconds = secondsSince(begin);
  publishRoadmap(&result);
  if (!result.success)
  {
    ROS_WARN_NAMED(kLogName, "%s: no plan: %s (%.3f s)", nodeName(), result.failure_reason.c_str(),
                   seconds);
    if (reason)
      *reason = result.failure_reason;
    return empty;
  }
  ROS_INFO_NAMED(kLogName,
                 "%s: plan of %zu poses, %.3f m, in %.3f s (roadmap %zu nodes, %zu edges%s)",
                 nodeName(), result.waypoints.size(), result.length, seconds, result.roadmap_nodes,
                 result.roadmap_edges, result.left_inflated_zone ? ", start near an obstacle" : "");
  return toPathMsg(result);
}

void PrmPlannerNode::extendForQuery(const Pose2D& start, const Pose2D& goal)
{
  if (!inflation_params_.allow_unknown || !last_map_ || !planner_)
    return;
  const OccupancyGrid& grid = planner_->inflatedMap();
  const auto inside = [&grid](const Pose2D& p)
  {
    CellIndex cell;
    return grid.worldToCell(p.x - kUnknownMargin, p.y - kUnknownMargin, cell) &&
           grid.worldToCell(p.x + kUnknownMargin, p.y + kUnknownMargin, cell);
  };
  if ((inside(start) && inside(goal)) || !std::isfinite(start.x) || !std::isfinite(start.y) ||
      !std::isfinite(goal.x) || !std::isfinite(goal.y))
    return;
  for (const Pose2D* p : {&start, &goal})
    if (!inside(*p))
      extent_points_.emplace_back(p->x, p->y);
  if (extent_points_.size() > kMaxExtentPoints)
    extent_points_.erase(extent_points_.begin(),
                         extent_points_.end() - static_cast<std::ptrdiff_t>(kMaxExtentPoints));
  ROS_INFO_NAMED(kLogName,
                 "%s: allow_unknown: the start or goal lies beyond the map: growing it with "
                 "unknown cells to contain it",
                 nodeName());
  onMap(last_map_);
}

nav_msgs::Path PrmPlannerNode::toPathMsg(const PlanResult& result) const
{
  nav_msgs::Path path;
  path.header.frame_id = params_.global_frame;
  path.header.stamp = ros::Time::now();
  for (const Pose2D& waypoint : result.waypoints)
  {
    geometry_msgs::PoseStamped pose;
    pose.header = path.header;
    pose.pose = toPoseMsg(waypoint);
    path.poses.push_back(pose);
  }
  return path;
}

void PrmPlannerNode::publishRoadmap(const PlanResult* result)
{
  visualization_msgs::Marker nodes =
      pointsMarker(params_.global_frame, ros::Time::now(), "nodes", kNodeMarkerSize,
                   colorMsg(0.1f, 0.3f, 0.9f, 0.8f));
  const std::vector<Point2D> positions = planner_->roadmapNodes();
  for (const Point2D& p : positions)
    nodes.points.push_back(toPointMsg(p.x, p.y));

  visualization_msgs::Marker edges = nodes;
  edges.ns = "edges";
  edges.type = visualization_msgs::Marker::LINE_LIST;
  edges.scale.x = kEdgeMarkerWidth;
  edges.color = colorMsg(0.5f, 0.5f, 0.8f, 0.4f);
  edges.points.clear();
  for (const auto& edge : planner_->roadmapEdges())
  {
    edges.points.push_back(toPointMsg(positions[edge.first].x, positions[edge.first].y));
    edges.points.push_back(toPointMsg(positions[edge.second].x, positions[edge.second].y));
  }

  visualization_msgs::Marker path = nodes;
  path.ns = "path";
  path.type = visualization_msgs::Marker::LINE_STRIP;
  path.scale.x = kPathMarkerWidth;
  path.color = colorMsg(0.9f, 0.2f, 0.1f, 1.0f);
  path.points.clear();
  if (result && result->success)
    for (const Pose2D& waypoint : result->waypoints)
      path.points.push_back(toPointMsg(waypoint.x, waypoint.y));
  // An empty LINE_STRIP is invalid in rviz: delete the old path instead.
  path.action = path.points.size() >= 2 ? visualization_msgs::Marker::ADD
                                        : visualization_msgs::Marker::DELETE;

  visualization_msgs::MarkerArray markers;
  markers.markers = {nodes, edges, path};
  roadmap_publisher_.publish(markers);
}

}  // namespace diff_drive_nav
