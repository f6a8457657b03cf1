#include "diff_drive_nav/ros/controller_node.h"

#include <geometry_msgs/Twist.h>
#include <std_msgs/String.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "diff_drive_nav/ControllerState.h"
#include "diff_drive_nav/core/message_age.h"
#include "diff_drive_nav/core/node_health.h"
#include "diff_drive_nav/core/obstacle_layer.h"
#include "diff_drive_nav/core/spline_reference.h"
#include "diff_drive_nav/core/twist_limiter.h"
#include "diff_drive_nav/ros/conversions.h"
#include "diff_drive_nav/ros/parameters.h"
#include "diff_drive_nav/ros/trajectory_conversions.h"

namespace diff_drive_nav
{
namespace
{
/// Seconds between repeats of the same warning while a condition lasts.
constexpr double kWarningPeriod = 2.0;

/// Issue 19: a robot this far behind its reference robot, along its heading [m], has not been
/// following the commands (a cmd_mux or motor_driver restart, a stall that outlasted
/// cmd_timeout, a pose lost for a while): the reference drove on, and catching up would cut the
/// trajectory's corners into walls. Tracking errors are a few centimetres otherwise
/// (BENCHMARKS.md), and the obstacle check slows the reference with the robot. The task is
/// dropped and the robot stopped instead. Only behind: a robot ahead of a reference that starts
/// from rest where the plan began (a hand-over that turned back) drives back to it at once.
constexpr double kMaxTrackingLag = 0.3;

/// /obstacle_map is republished at most this often when later scans clear cells of it [s].
constexpr double kLayerPublishPeriod = 1.0;

/// Below these the braking command counts as rest [m/s, rad/s].
constexpr double kBrakeRestLinear = 1e-3;
constexpr double kBrakeRestAngular = 1e-3;

/// How long a goal in another frame may wait for its transform into the map frame [s].
constexpr double kGoalTransformTimeout = 0.2;

std::string describe(const ControllerParams& params, const ControllerNodeParams& node)
{
  std::ostringstream text;
  text << "mode=" << toString(params.mode) << ", k_rho=" << params.point_to_point.k_rho
       << ", k_alpha=" << params.point_to_point.k_alpha
       << ", k_beta=" << params.point_to_point.k_beta << ", k_v=" << params.lyapunov.k_v
       << ", k_omega=" << params.lyapunov.k_omega << ", k1=" << params.tracking.k1
       << ", k3=" << params.tracking.k3 << ", k4=" << params.tracking.k4 << ", rate=" << node.rate
       << " Hz, xy_tolerance=" << params.xy_tolerance
       << " m, yaw_tolerance=" << params.yaw_tolerance
       << " rad, reverse_hysteresis=" << params.reverse_hysteresis
       << " rad, start_turn_threshold=" << params.start_turn_threshold
       << " rad, waypoint_tolerance=" << params.waypoint_tolerance
       << " m, max_linear_acceleration=" << params.limits.acceleration.max_linear
       << " m/s^2, max_angular_acceleration=" << params.limits.acceleration.max_angular
       << " rad/s^2, pose_timeout=" << node.pose_timeout
       << " s, max_trajectory_age=" << node.max_trajectory_age << " s, frames " << node.map_frame
       << " -> " << node.base_frame;
  return text.str();
}

ControllerNodeParams loadNodeParams(const ros::NodeHandle& private_nh)
{
  ControllerNodeParams params;
  private_nh.param("rate", params.rate, params.rate);
  private_nh.param("pose_timeout", params.pose_timeout, params.pose_timeout);
  private_nh.param("max_trajectory_age", params.max_trajectory_age, params.max_trajectory_age);
  private_nh.param("map_frame", params.map_frame, params.map_frame);
  private_nh.param("base_frame", params.base_frame, params.base_frame);
  params.validate();
  return params;
}

bool isFinite(const Pose2D& pose)
{
  return std::isfinite(pose.x) && std::isfinite(pose.y) && std::isfinite(pose.theta);
}
}  // namespace

ControllerParams loadControllerParams(const ros::NodeHandle& nh, const ros::NodeHandle& private_nh)
{
  ControllerParams params;
  params.limits = TwistLimits::fromRobot(loadRobotParams(nh, private_nh));
  std::string mode = toString(params.mode);
  private_nh.param("mode", mode, mode);
  params.mode = parseControlMode(mode);
  PointToPointGains& p2p = params.point_to_point;
  private_nh.param("k_rho", p2p.k_rho, p2p.k_rho);
  private_nh.param("k_alpha", p2p.k_alpha, p2p.k_alpha);
  private_nh.param("k_beta", p2p.k_beta, p2p.k_beta);
  private_nh.param("k_v", params.lyapunov.k_v, params.lyapunov.k_v);
  private_nh.param("k_omega", params.lyapunov.k_omega, params.lyapunov.k_omega);
  private_nh.param("k1", params.tracking.k1, params.tracking.k1);
  private_nh.param("k3", params.tracking.k3, params.tracking.k3);
  private_nh.param("k4", params.tracking.k4, params.tracking.k4);
  private_nh.param("xy_tolerance", params.xy_tolerance, params.xy_tolerance);
  private_nh.param("yaw_tolerance", params.yaw_tolerance, params.yaw_tolerance);
  private_nh.param("reverse_hysteresis", params.reverse_hysteresis, params.reverse_hysteresis);
  private_nh.param("start_turn_threshold", params.start_turn_threshold,
                   params.start_turn_threshold);
  private_nh.param("waypoint_tolerance", params.waypoint_tolerance, params.waypoint_tolerance);
  AccelerationLimits& acceleration = params.limits.acceleration;
  private_nh.param("max_linear_acceleration", acceleration.max_linear, acceleration.max_linear);
  private_nh.param("max_angular_acceleration", acceleration.max_angular, acceleration.max_angular);
  params.validate();
  return params;
}

ObstacleGuardParams loadObstacleGuardParams(const ros::NodeHandle& private_nh,
                                            const ControllerParams& controller)
{
  ObstacleGuardParams p;
  private_nh.param("obstacle_check", p.enabled, p.enabled);
  private_nh.param("obstacle_deceleration", p.deceleration, p.deceleration);
  private_nh.param("obstacle_latency", p.latency, p.latency);
  private_nh.param("obstacle_stop_distance", p.stop_distance, p.stop_distance);
  private_nh.param("obstacle_corridor_margin", p.corridor_margin, p.corridor_margin);
  private_nh.param("obstacle_map_tolerance", p.map_tolerance, p.map_tolerance);
  private_nh.param("obstacle_resume_distance", p.resume_distance, p.resume_distance);
  private_nh.param("obstacle_sample_time", p.sample_time, p.sample_time);
  private_nh.param("replan_timeout", p.replan_timeout, p.replan_timeout);
  private_nh.param("scan_timeout", p.scan_timeout, p.scan_timeout);
  int threshold = p.occupied_threshold;
  private_nh.param("occupied_threshold", threshold, threshold);
  // Clamped into the type's range only; validate() then names a value outside 1..100.
  p.occupied_threshold = static_cast<std::int8_t>(std::clamp(threshold, -1, 127));
  p.validate(controller.limits.acceleration.max_linear);
  return p;
}

ControllerNode::ControllerNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh)
    : private_nh_(private_nh),
      node_params_(loadNodeParams(private_nh)),
      controller_(loadControllerParams(nh, private_nh)),
      task_mode_(controller_.params().mode),
      tf_listener_(tf_buffer_),
      guard_(loadObstacleGuardParams(private_nh, controller_.params()),
             controller_.params().limits.acceleration.max_linear),
      robot_radius_(loadRobotParams(nh, private_nh).robot_radius)
{
  ROS_INFO("controller: %s", describe(controller_.params(), node_params_).c_str());
  controller_.setControlPeriod(1.0 / node_params_.rate);
  const ObstacleGuardParams& g = guard_.params();
  ROS_INFO(
      "controller: obstacle check %s: deceleration %g m/s^2, latency %g s, stop %g m before "
      "contact, corridor robot_radius %g + %g m, map tolerance %g m, resume after %g m free, "
      "replan_timeout %g s, scan_timeout %g s, look-ahead %g m",
      g.enabled ? "on" : "off", g.deceleration, g.latency, g.stop_distance, robot_radius_,
      g.corridor_margin, g.map_tolerance, g.resume_distance, g.replan_timeout, g.scan_timeout,
      g.horizon(controller_.params().limits.max_linear_speed));
  if (g.enabled)
  {
    // A queue of several: a burst of bad scans must not push the real one out before onScan.
    scan_subscriber_ = nh.subscribe("scan", 10, &ControllerNode::onScan, this);
    map_subscriber_ = nh.subscribe("map", 1, &ControllerNode::onMap, this);
  }
  obstacle_state_publisher_ = private_nh.advertise<std_msgs::String>("obstacle_state", 1, true);
  obstacle_map_publisher_ = nh.advertise<nav_msgs::OccupancyGrid>("obstacle_map", 1, true);
  std_msgs::String state;
  state.data = toString(guard_.state());
  obstacle_state_publisher_.publish(state);
  cmd_vel_publisher_ = nh.advertise<geometry_msgs::Twist>("cmd_vel", 1);
  state_publisher_ = private_nh.advertise<ControllerState>("state", 1, true);
  trajectory_subscriber_ = nh.subscribe("trajectory", 1, &ControllerNode::onTrajectory, this);
  goal_subscriber_ = private_nh.subscribe("goal", 1, &ControllerNode::onGoal, this);
  timer_ = nh.createTimer(ros::Duration(1.0 / node_params_.rate), &ControllerNode::onTimer, this);
  brake_service_ = private_nh.advertiseService("brake", &ControllerNode::onBrake, this);
  clear_obstacles_service_ =
      private_nh.advertiseService("clear_obstacles", &ControllerNode::onClearObstacles, this);
  reconfigure_ = std::make_unique<ControllerReconfigure>(private_nh, controller_);
  diagnostics_.setHardwareID("none");
  diagnostics_.add("pose, obstacles and task", this, &ControllerNode::diagnose);
  diagnostics_timer_ =
      nh.createTimer(ros::Duration(1.0), [this](const ros::TimerEvent&) { diagnostics_.update(); });
}

void ControllerNode::diagnose(diagnostic_updater::DiagnosticStatusWrapper& status)
{
  ControllerHealth health;
  health.pose_timeout = node_params_.pose_timeout;
  try
  {
    const geometry_msgs::TransformStamped pose =
        tf_buffer_.lookupTransform(node_params_.map_frame, node_params_.base_frame, ros::Time(0));
    health.has_pose = true;
    health.pose_age = (ros::Time::now() - pose.header.stamp).toSec();
  }
  catch (const tf2::TransformException& error)
  {
    health.pose_problem = error.what();
  }
  health.task = active_;
  health.phase = last_phase_;
  health.goal = goal_text_;
  health.obstacle = toString(guard_.state());
  const HealthReport report = assessController(health);
  status.summary(static_cast<unsigned char>(report.level), report.message);
  status.add("pose", node_params_.map_frame + " -> " + node_params_.base_frame);
  status.add("pose age [s]", health.has_pose ? health.pose_age : -1.0);
  status.add("pose_timeout [s]", health.pose_timeout);
  status.add("obstacle state", health.obstacle);
  status.add("task", active_ ? "running" : "none");
  status.add("phase", last_phase_);
  status.add("goal", goal_text_.empty() ? "none" : goal_text_);
  status.add("mode", toString(task_mode_));
}

void ControllerNode::refreshMode()
{
  std::string name = toString(controller_.params().mode);
  private_nh_.getParam("mode", name);
  try
  {
    controller_.setMode(parseControlMode(name));
  }
  catch (const std::invalid_argument& error)
  {
    ROS_ERROR("controller: %s; keeping mode %s", error.what(),
              toString(controller_.params().mode).c_str());
  }
  task_mode_ = controller_.params().mode;
}

void ControllerNode::onTrajectory(const Trajectory& msg)
{
  SplineTrajectory trajectory;
  try
  {
    if (!msg.header.frame_id.empty() && msg.header.frame_id != node_params_.map_frame)
      throw std::invalid_argument("frame '" + msg.header.frame_id + "' is not the map frame '" +
                                  node_params_.map_frame + "'");
    trajectory = fromMsg(msg);
  }
  catch (const std::invalid_argument& error)
  {
    ROS_ERROR("controller: /trajectory rejected, robot stopped: %s", error.what());
    stopRobot();
    return;
  }
  if (trajectory.empty())
  {
    ROS_INFO("controller: empty /trajectory: robot stopped");
    stopRobot();
    return;
  }
  // A replay (a latched /trajectory handed to a restarted controller, or the same one again)
  // must not move the robot: it is ignored, and a task in progress goes on.
  std::string stale = stalenessError(msg.start_time.toSec(), ros::Time::now().toSec(),
                                     node_params_.max_trajectory_age);
  if (stale.empty() && !last_start_time_.isZero() && msg.start_time <= last_start_time_)
    stale = "it does not start after the last trajectory accepted: a repeat";
  if (!stale.empty())
  {
    ROS_ERROR_THROTTLE(1.0, "controller: /trajectory refused, %s", stale.c_str());
    return;
  }
  last_start_time_ = msg.start_time;
  refreshMode();
  guard_.reset();
  braking_ = false;
  trajectory_stamp_ = msg.header.stamp;
  {
    const Eigen::Vector2d end = trajectory.waypoint(trajectory.segmentCount());
    char text[80];
    std::snprintf(text, sizeof(text), "(%.2f, %.2f, %.2f), trajectory of %.1f s", end.x(), end.y(),
                  trajectory.finalHeading(), trajectory.duration());
    goal_text_ = text;
  }
  if (task_mode_ == ControlMode::kTracking)
  {
    const double final_heading = trajectory.finalHeading();
    auto reference = std::make_shared<SplineReference>(std::move(trajectory));
    progress_ = TrajectoryProgress(*reference);
    controller_.setTrajectory(reference, msg.start_time.toSec(), final_heading);
  }
  else
  {
    controller_.setWaypoints(waypointPoses(trajectory));
  }
  active_ = true;
  ROS_INFO("controller: new trajectory, %zu segments, %.2f s, mode %s", msg.knot_times.size() - 1,
           msg.knot_times.back(), toString(task_mode_).c_str());
}

void ControllerNode::onGoal(const geometry_msgs::PoseStamped& msg)
{
  Pose2D goal;
  try
  {
    geometry_msgs::PoseStamped in_map = msg;
    if (!msg.header.frame_id.empty() && msg.header.frame_id != node_params_.map_frame)
      in_map =
          tf_buffer_.transform(msg, node_params_.map_frame, ros::Duration(kGoalTransformTimeout));
    goal = toPose2D(in_map.pose);
  }
  catch (const tf2::TransformException& error)
  {
    ROS_ERROR("controller: goal in frame '%s' ignored, no transform to '%s': %s",
              msg.header.frame_id.c_str(), node_params_.map_frame.c_str(), error.what());
    return;
  }
  if (!isFinite(goal))
  {
    ROS_ERROR("controller: goal ignored, it is not finite");
    return;
  }
  refreshMode();
  braking_ = false;
  trajectory_stamp_ = ros::Time();
  controller_.setGoal(goal);
  active_ = true;
  {
    char text[80];
    std::snprintf(text, sizeof(text), "(%.2f, %.2f, %.2f)", goal.x, goal.y, goal.theta);
    goal_text_ = text;
  }
  ROS_INFO(
      "controller: new goal (%.3f, %.3f, %.3f), mode %s%s", goal.x, goal.y, goal.theta,
      toString(task_mode_).c_str(),
      task_mode_ == ControlMode::kTracking ? " (a goal has no reference: point_to_point law)" : "");
}

bool ControllerNode::lookUpPose(Pose2D& pose)
{
  geometry_msgs::TransformStamped transform;
  try
  {
    transform =
        tf_buffer_.lookupTransform(node_params_.map_frame, node_params_.base_frame, ros::Time(0));
  }
  catch (const tf2::TransformException& error)
  {
    ROS_WARN_THROTTLE(kWarningPeriod, "controller: no pose %s -> %s (%s): robot stopped",
                      node_params_.map_frame.c_str(), node_params_.base_frame.c_str(),
                      error.what());
    return false;
  }
  const double age = (ros::Time::now() - transform.header.stamp).toSec();
  if (age > node_params_.pose_timeout)
  {
    ROS_WARN_THROTTLE(kWarningPeriod,
                      "controller: pose %s -> %s is %.2f s old (> pose_timeout %.2f s): robot "
                      "stopped",
                      node_params_.map_frame.c_str(), node_params_.base_frame.c_str(), age,
                      node_params_.pose_timeout);
    return false;
  }
  pose = toPose2D(transform.transform);
  return true;
}

void ControllerNode::onTimer(const ros::TimerEvent& /*event*/)
{
  if (obstacle_layer_)
    placePendingScan();  // idle too: later scans clear marks of obstacles that have gone
  if (layer_dirty_ && (ros::Time::now() - layer_published_).toSec() >= kLayerPublishPeriod)
    publishObstacleLayer();
  if (!active_)
    return;
  if (braking_)
  {
    brakeStep();
    return;
  }
  Pose2D pose;
  if (!lookUpPose(pose))
  {
    // Hold the task but do not drive blind; ramp up from rest when the pose returns.
    controller_.resetCommand();
    publishCommand(Twist2D{});
    publishState(ControllerOutput{}, "no_pose");
    return;
  }
  checkObstacles();
  const ControllerOutput output = controller_.update(pose, ros::Time::now().toSec());
  if (output.phase == ControlPhase::kTracking && -output.tracking.e1 > kMaxTrackingLag)
  {
    ROS_ERROR(
        "controller: the robot is %.2f m behind its reference robot (> %.2f m): the "
        "commands were not followed (cmd_vel not reaching the wheels, a stall, the pose "
        "lost); trajectory dropped, robot stopped",
        -output.tracking.e1, kMaxTrackingLag);
    stopRobot();
    return;
  }
  publishCommand(output.command);
  publishState(output, toString(output.phase));
  if (output.phase == ControlPhase::kReached || output.phase == ControlPhase::kIdle)
  {
    active_ = false;  // the zero just sent stops the robot; stay silent until the next task
    if (output.goal_reached)
      ROS_INFO("controller: goal reached at (%.3f, %.3f, %.3f)", pose.x, pose.y, pose.theta);
  }
}

void ControllerNode::onScan(const sensor_msgs::LaserScan::ConstPtr& msg)
{
  // Cheap early rejection: a flood of scans that can never be placed (1 kHz in an unknown
  // frame) must not take the place of the real ones, which wait here for their transform.
  // No transform at all between the frames (not merely none yet at the scan's stamp).
  std::string error;
  if (msg->header.frame_id.empty() ||
      !tf_buffer_.canTransform(node_params_.map_frame, msg->header.frame_id, ros::Time(0), &error))
  {
    ROS_WARN_THROTTLE(kWarningPeriod,
                      "controller: scan on %s dropped: frame '%s' has no transform to '%s'%s%s",
                      scan_subscriber_.getTopic().c_str(), msg->header.frame_id.c_str(),
                      node_params_.map_frame.c_str(), error.empty() ? "" : ": ", error.c_str());
    return;
  }
  // Placed in the timer once tf has the pose of the scan's stamp: waiting for it here would
  // block the control cycles of this single-threaded node.
  pending_scan_ = msg;
}

void ControllerNode::placePendingScan()
{
  if (!pending_scan_)
    return;
  const sensor_msgs::LaserScan& scan = *pending_scan_;
  geometry_msgs::TransformStamped laser;
  try
  {
    // The pose the scan was taken from: a scan placed with a later pose would move with the
    // robot until the next one.
    if (!tf_buffer_.canTransform(node_params_.map_frame, scan.header.frame_id, scan.header.stamp))
    {
      if ((ros::Time::now() - scan.header.stamp).toSec() > guard_.params().scan_timeout)
        throw tf2::TransformException("none at the scan's stamp within scan_timeout");
      return;  // try again next cycle
    }
    laser =
        tf_buffer_.lookupTransform(node_params_.map_frame, scan.header.frame_id, scan.header.stamp);
  }
  catch (const tf2::TransformException& error)
  {
    ROS_WARN_THROTTLE(kWarningPeriod, "controller: scan in '%s' dropped, no transform to '%s': %s",
                      scan.header.frame_id.c_str(), node_params_.map_frame.c_str(), error.what());
    pending_scan_.reset();
    return;
  }
  clearSeenThroughCells(scan, toPose2D(laser.transform));
  scan_points_ = scanPoints(toPose2D(laser.transform), scan.angle_min, scan.angle_increment,
                            scan.ranges, scan.range_min, scan.range_max);
  unexplained_points_ = unexplainedPoints(
      scan_points_, map_.get(), guard_.params().occupied_threshold, guard_.params().map_tolerance);
  scan_stamp_ = scan.header.stamp;
  pending_scan_.reset();
}

void ControllerNode::onMap(const nav_msgs::OccupancyGrid& msg)
{
  try
  {
    map_ = std::make_unique<OccupancyGrid>(fromMsg(msg));
    map_header_ = msg.header;
    obstacle_layer_.reset();
  }
  catch (const std::invalid_argument& error)
  {
    ROS_ERROR("controller: /map refused, %s: %s",
              map_ ? "keeping the previous map" : "still no map", error.what());
  }
}

double ControllerNode::freeLength(const ReferenceTrajectory& trajectory) const
{
  // Two rules (docs/obstacles.md): a point the static map does not explain blocks within the
  // corridor robot_radius + corridor_margin; any point at all, a wall included, blocks within
  // the bare robot_radius, since the robot would touch it there.
  const ObstacleGuardParams& p = guard_.params();
  const double horizon = p.horizon(controller_.params().limits.max_linear_speed);
  const double clock = controller_.trajectoryClock();
  return std::min(
      freePathLength(trajectory, clock, horizon, robot_radius_ + p.corridor_margin,
                     unexplained_points_, p.sample_time),
      freePathLength(trajectory, clock, horizon, robot_radius_, scan_points_, p.sample_time));
}

void ControllerNode::checkObstacles()
{
  placePendingScan();
  const ReferenceTrajectory* trajectory = controller_.trackedTrajectory();
  if (!guard_.params().enabled || !trajectory || scan_stamp_.isZero())
    return;          // no scan yet: no laser on this robot, drive as without the check
  double cap = 0.0;  // a stale scan holds the robot
  const double age = (ros::Time::now() - scan_stamp_).toSec();
  if (age > guard_.params().scan_timeout)
    ROS_WARN_THROTTLE(kWarningPeriod,
                      "controller: latest scan %.2f s old (> scan_timeout): waiting", age);
  else
    cap = guard_.update(freeLength(*trajectory), ros::Time::now().toSec());
  controller_.setReferenceSpeedCap(cap, guard_.params().deceleration);
  reportGuardState();
}

void ControllerNode::reportGuardState()
{
  if (guard_.state() == reported_guard_state_)
    return;
  reported_guard_state_ = guard_.state();
  ROS_INFO("controller: obstacle check: %s", toString(reported_guard_state_).c_str());
  std_msgs::String state;
  state.data = toString(reported_guard_state_);
  obstacle_state_publisher_.publish(state);
  if (reported_guard_state_ == GuardState::kBlocked)
    requestDetour();
}

void ControllerNode::requestDetour()
{
  if (!map_)
  {
    ROS_WARN("controller: blocked, but no /map to mark the obstacle in: waiting");
    return;
  }
  // The layer keeps what earlier detours marked (one seen again from another side is still
  // there); a new /map starts it afresh.
  if (!obstacle_layer_)
    obstacle_layer_ = std::make_unique<OccupancyGrid>(*map_);
  markPoints(unexplained_points_, *obstacle_layer_);
  publishObstacleLayer();
  ROS_INFO("controller: blocked for %.1f s: %zu scan points marked on /obstacle_map for a detour",
           ros::Time::now().toSec() - guard_.stoppedSince(), unexplained_points_.size());
}

void ControllerNode::publishObstacleLayer()
{
  if (!obstacle_layer_)
    return;
  obstacle_map_publisher_.publish(toMsg(*obstacle_layer_, map_header_.frame_id, ros::Time::now()));
  layer_published_ = ros::Time::now();
  layer_dirty_ = false;
}

void ControllerNode::clearSeenThroughCells(const sensor_msgs::LaserScan& scan, const Pose2D& laser)
{
  if (!obstacle_layer_ || !map_)
    return;
  // The obstacle's own cell stays: the beam is walked up to map_tolerance before its return.
  const std::size_t cleared =
      clearSeenThrough(*obstacle_layer_, *map_, laser, scan.angle_min, scan.angle_increment,
                       scan.ranges, scan.range_min, scan.range_max, guard_.params().map_tolerance);
  if (cleared == 0)
    return;
  ROS_INFO_THROTTLE(kWarningPeriod, "controller: %zu marked obstacle cells seen through: cleared",
                    cleared);
  layer_dirty_ = true;
}

bool ControllerNode::onClearObstacles(std_srvs::Empty::Request& /*request*/,
                                      std_srvs::Empty::Response& /*response*/)
{
  if (!map_)
  {
    ROS_INFO("controller: clear_obstacles: no /map yet, nothing marked");
    return true;
  }
  const std::size_t marked = obstacle_layer_ ? markedCells(*obstacle_layer_, *map_) : 0;
  obstacle_layer_ = std::make_unique<OccupancyGrid>(*map_);
  publishObstacleLayer();
  ROS_INFO("controller: clear_obstacles: %zu marked cells cleared, /obstacle_map = /map", marked);
  return true;
}

bool ControllerNode::onBrake(std_srvs::Empty::Request& /*request*/,
                             std_srvs::Empty::Response& /*response*/)
{
  if (!active_ || (std::abs(last_command_.v) < kBrakeRestLinear &&
                   std::abs(last_command_.omega) < kBrakeRestAngular))
  {
    stopRobot();
    return true;
  }
  ROS_INFO("controller: brake: from v %.3f m/s, omega %.3f rad/s to rest", last_command_.v,
           last_command_.omega);
  braking_ = true;
  return true;
}

void ControllerNode::brakeStep()
{
  const ros::Time now = ros::Time::now();
  const double dt = std::max(0.0, (now - last_command_time_).toSec());
  const Twist2D command = limitTwist(Twist2D{}, last_command_, dt, controller_.params().limits);
  if (std::abs(command.v) < kBrakeRestLinear && std::abs(command.omega) < kBrakeRestAngular)
  {
    stopRobot();
    ROS_INFO("controller: braked to rest");
    return;
  }
  publishCommand(command);
  ControllerOutput output;
  output.command = command;
  publishState(output, "braking");
}

void ControllerNode::stopRobot()
{
  braking_ = false;
  controller_.stop();
  publishCommand(Twist2D{});
  publishState(ControllerOutput{}, toString(ControlPhase::kIdle));
  active_ = false;
}

void ControllerNode::publishCommand(const Twist2D& command)
{
  geometry_msgs::Twist msg = toTwistMsg(command);
  if (!diff_drive_nav::isFinite(msg))
  {
    ROS_ERROR_THROTTLE(kWarningPeriod, "controller: non-finite command replaced by zero");
    msg = geometry_msgs::Twist();
  }
  cmd_vel_publisher_.publish(msg);
  last_command_ = toTwist2D(msg);
  last_command_time_ = ros::Time::now();
}

void ControllerNode::publishState(const ControllerOutput& output, const std::string& phase)
{
  ControllerState state;
  state.header.stamp = ros::Time::now();
  state.header.frame_id = node_params_.map_frame;
  state.mode = toString(task_mode_);
  state.phase = phase;
  last_phase_ = phase;
  state.driving_backwards = output.direction == DriveDirection::kBackward;
  state.rho = output.polar.rho;
  state.alpha = output.polar.alpha;
  state.beta = output.polar.beta;
  state.e1 = output.tracking.e1;
  state.e2 = output.tracking.e2;
  state.e3 = output.tracking.e3;
  state.reference_x = output.reference.pose.x;
  state.reference_y = output.reference.pose.y;
  state.reference_theta = output.reference.pose.theta;
  state.reference_v = output.reference.v;
  state.reference_omega = output.reference.omega;
  state.v = output.command.v;
  state.omega = output.command.omega;
  state.goal_reached = output.goal_reached;
  state.trajectory_stamp = trajectory_stamp_;
  const ReferenceTrajectory* tracked = controller_.trackedTrajectory();
  if (tracked && phase != "braking")
  {
    const double clock = controller_.trajectoryClock();
    state.distance_remaining = progress_.remainingDistance(clock);
    state.time_remaining = progress_.remainingTime(clock);
  }
  else if (phase == toString(ControlPhase::kApproach) || phase == toString(ControlPhase::kAlign))
  {
    state.distance_remaining = output.polar.rho;
  }
  if (tracked && controller_.trajectoryStart() >= 0.0)
  {
    state.trajectory_start.fromSec(controller_.trajectoryStart());
    state.trajectory_clock = controller_.trajectoryClock();
  }
  state_publisher_.publish(state);
}

}  // namespace diff_drive_nav
