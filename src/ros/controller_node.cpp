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
#include "diff_drive_nav/core/kinematics.h"
#include "diff_drive_nav/core/message_age.h"
#include "diff_drive_nav/core/node_health.h"
#include "diff_drive_nav/core/spline_reference.h"
#include "diff_drive_nav/core/twist_limiter.h"
#include "diff_drive_nav/ros/clock.h"
#include "diff_drive_nav/ros/conversions.h"
#include "diff_drive_nav/ros/logging.h"
#include "diff_drive_nav/ros/parameters.h"
#include "diff_drive_nav/ros/trajectory_conversions.h"

namespace diff_drive_nav
{
namespace
{
constexpr char kLogName[] = "controller";

/// A robot this far behind its reference robot, along its heading [m], has not been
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

}  // namespace

ControllerSettings loadControllerSettings(const ros::NodeHandle& nh,
                                          const ros::NodeHandle& private_nh)
{
  ParameterReader reader(nh, private_nh);
  ControllerSettings settings;
  ControllerNodeParams& node = settings.node;
  reader.read("rate", node.rate, "Hz");
  reader.read("pose_timeout", node.pose_timeout, "s");
  reader.read("tick_offset", node.tick_offset, "s");
  reader.read("max_trajectory_age", node.max_trajectory_age, "s");
  reader.read("map_frame", node.map_frame);
  reader.read("odom_frame", node.odom_frame);
  reader.read("base_frame", node.base_frame);
  node.validate();

  ControllerParams& control = settings.control;
  control.limits = TwistLimits::fromRobot(reader.robot());
  settings.robot_radius = reader.robot().robot_radius;
  reader.readChoice("mode", control.mode, parseControlMode);
  PointToPointGains& p2p = control.point_to_point;
  reader.read("k_rho", p2p.k_rho);
  reader.read("k_alpha", p2p.k_alpha);
  reader.read("k_beta", p2p.k_beta);
  reader.read("k_v", control.lyapunov.k_v);
  reader.read("k_omega", control.lyapunov.k_omega);
  reader.read("k1", control.tracking.k1);
  reader.read("k3", control.tracking.k3);
  reader.read("k4", control.tracking.k4);
  reader.read("xy_tolerance", control.xy_tolerance, "m");
  reader.read("yaw_tolerance", control.yaw_tolerance, "rad");
  reader.read("reverse_hysteresis", control.reverse_hysteresis, "rad");
  reader.read("start_turn_threshold", control.start_turn_threshold, "rad");
  reader.read("waypoint_tolerance", control.waypoint_tolerance, "m");
  AccelerationLimits& acceleration = control.limits.acceleration;
  reader.read("max_linear_acceleration", acceleration.max_linear, "m/s^2");
  reader.read("max_angular_acceleration", acceleration.max_angular, "rad/s^2");
  control.validate();

  ObstacleGuardParams& guard = settings.guard;
  reader.read("obstacle_check", guard.enabled);
  reader.read("obstacle_deceleration", guard.deceleration, "m/s^2");
  reader.read("obstacle_latency", guard.latency, "s");
  reader.read("obstacle_stop_distance", guard.stop_distance, "m");
  reader.read("obstacle_corridor_margin", guard.corridor_margin, "m");
  reader.read("obstacle_map_tolerance", guard.map_tolerance, "m");
  reader.read("obstacle_resume_distance", guard.resume_distance, "m");
  reader.read("obstacle_sample_time", guard.sample_time, "s");
  reader.read("replan_timeout", guard.replan_timeout, "s");
  reader.read("scan_timeout", guard.scan_timeout, "s");
  reader.readInteger("occupied_threshold", guard.occupied_threshold);
  guard.validate(acceleration.max_linear);
  reader.note("obstacle_look_ahead", guard.horizon(control.limits.max_linear_speed), "m");
  reader.log(kLogName);
  return settings;
}

ControllerNode::ControllerNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh)
    : ControllerNode(nh, private_nh, loadControllerSettings(nh, private_nh))
{
}

ControllerNode::ControllerNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh,
                               const ControllerSettings& settings)
    : private_nh_(private_nh),
      node_params_(settings.node),
      controller_(settings.control),
      task_mode_(controller_.params().mode),
      // No Nagle delay on /tf: on the simulated clock a pose held back would be a pose late.
      tf_listener_(tf_buffer_, true, ros::TransportHints().tcpNoDelay()),
      guard_(settings.guard, controller_.params().limits.acceleration.max_linear),
      robot_radius_(settings.robot_radius),
      scene_(guard_.params(), robot_radius_)
{
  controller_.setControlPeriod(1.0 / node_params_.rate);
  const ObstacleGuardParams& g = guard_.params();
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
  // A latched /trajectory handed to a restarted controller is judged by its age, and refused
  // with a throttled log line: both need a valid ROS time (ros/clock.h).
  waitForFirstClock(kLogName, "trajectories are judged against time 0");
  started_ = ros::Time::now();
  trajectory_subscriber_ = nh.subscribe("trajectory", 1, &ControllerNode::onTrajectory, this);
  goal_subscriber_ = private_nh.subscribe("goal", 1, &ControllerNode::onGoal, this);
  // ~tick: the stamp of every tick once its command is out, task or not (the simulator's lockstep
  // gate waits for it on the simulated clock).
  tick_publisher_ = private_nh.advertise<std_msgs::Header>("tick", 10);
  timer_ = std::make_unique<GridTimer>(nh, 1.0 / node_params_.rate, node_params_.tick_offset,
                                       [this](const ros::TimerEvent& event)
                                       {
                                         onTimer(event);
                                         std_msgs::Header tick;
                                         tick.stamp = event.current_expected;  // on the grid
                                         tick_publisher_.publish(tick);
                                       });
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
  const LatestPose latest = latestPose();
  health.has_pose = latest.problem.empty();
  health.pose_age = latest.age;
  health.pose_problem = latest.problem;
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
    ROS_ERROR_NAMED(kLogName, "%s: %s; keeping mode %s", nodeName(), error.what(),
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
    ROS_ERROR_NAMED(kLogName, "%s: /trajectory rejected, robot stopped: %s", nodeName(),
                    error.what());
    stopRobot();
    return;
  }
  if (trajectory.empty())
  {
    ROS_INFO_NAMED(kLogName, "%s: empty /trajectory: robot stopped", nodeName());
    stopRobot();
    return;
  }
  // A replay (a latched /trajectory handed to a restarted controller, or the same one again)
  // must not move the robot: it is ignored, and a task in progress goes on.
  std::string stale = stalenessError(msg.start_time.toSec(), ros::Time::now().toSec(),
                                     node_params_.max_trajectory_age);
  // The age alone lets a replay through when the controller restarts within
  // max_trajectory_age of the trajectory's start (a respawn while the simulated clock waited).
  if (stale.empty())
    stale = predatesError(msg.start_time.toSec(), started_.toSec());
  if (stale.empty() && !last_start_time_.isZero() && msg.start_time <= last_start_time_)
    stale = "it does not start after the last trajectory accepted: a repeat";
  if (!stale.empty())
  {
    ROS_ERROR_THROTTLE_NAMED(kBadInputLogPeriod, kLogName, "%s: /trajectory refused, %s",
                             nodeName(), stale.c_str());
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
  ROS_INFO_NAMED(kLogName, "%s: new trajectory, %zu segments, %.2f s, mode %s", nodeName(),
                 msg.knot_times.size() - 1, msg.knot_times.back(), toString(task_mode_).c_str());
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
    ROS_ERROR_NAMED(kLogName, "%s: goal in frame '%s' ignored, no transform to '%s': %s",
                    nodeName(), msg.header.frame_id.c_str(), node_params_.map_frame.c_str(),
                    error.what());
    return;
  }
  if (!isFinite(goal))
  {
    ROS_ERROR_NAMED(kLogName, "%s: goal ignored, it is not finite", nodeName());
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
  ROS_INFO_NAMED(
      kLogName, "%s: new goal (%.3f, %.3f, %.3f), mode %s%s", nodeName(), goal.x, goal.y,
      goal.theta, toString(task_mode_).c_str(),
      task_mode_ == ControlMode::kTracking ? " (a goal has no reference: point_to_point law)" : "");
}

ControllerNode::LatestPose ControllerNode::latestPose() const
{
  // Not map -> base_link at the two transforms' latest common time: a localizer that matches a
  // scan 0.3 s after it was taken would make every pose that old, and a robot turning at
  // 2 rad/s would be steered on a heading 0.6 rad behind (the mapping localizer on a busy
  // machine). The correction map -> odom changes slowly; the odometry is fresh.
  LatestPose latest;
  try
  {
    const geometry_msgs::TransformStamped odometry =
        tf_buffer_.lookupTransform(node_params_.odom_frame, node_params_.base_frame, ros::Time(0));
    const geometry_msgs::TransformStamped correction =
        tf_buffer_.lookupTransform(node_params_.map_frame, node_params_.odom_frame, ros::Time(0));
    latest.pose = composePoses(toPose2D(correction.transform), toPose2D(odometry.transform));
    latest.stamp = odometry.header.stamp;
    const ros::Time now = ros::Time::now();
    latest.age = (now - odometry.header.stamp).toSec();
    // A static map -> odom (stamp zero: no localisation, odometry alone) never goes stale.
    if (!correction.header.stamp.isZero())
      latest.age = std::max(latest.age, (now - correction.header.stamp).toSec());
  }
  catch (const tf2::TransformException& error)
  {
    latest.problem = error.what();
  }
  return latest;
}

bool ControllerNode::lookUpPose(Pose2D& pose, ros::Time& stamp)
{
  const LatestPose latest = latestPose();
  if (!latest.problem.empty())
  {
    ROS_WARN_THROTTLE_NAMED(kWarningPeriod, kLogName, "%s: no pose %s -> %s (%s): robot stopped",
                            nodeName(), node_params_.map_frame.c_str(),
                            node_params_.base_frame.c_str(), latest.problem.c_str());
    return false;
  }
  if (latest.age > node_params_.pose_timeout)
  {
    ROS_WARN_THROTTLE_NAMED(kWarningPeriod, kLogName,
                            "%s: pose %s -> %s is %.2f s old (> pose_timeout %.2f s): robot "
                            "stopped",
                            nodeName(), node_params_.map_frame.c_str(),
                            node_params_.base_frame.c_str(), latest.age, node_params_.pose_timeout);
    return false;
  }
  pose = latest.pose;
  stamp = latest.stamp;
  return true;
}

void ControllerNode::onTimer(const ros::TimerEvent& /*event*/)
{
  if (scene_.layer())
    placePendingScan();  // idle too: later scans clear marks of obstacles that have gone
  if (layer_dirty_ && (ros::Time::now() - layer_published_).toSec() >= kLayerPublishPeriod)
    publishObstacleLayer();
  const bool command_taker_left = commandTakerLeft();
  if (!active_)
    return;
  if (command_taker_left)
  {
    ROS_ERROR_NAMED(kLogName,
                    "%s: %s lost its last subscriber (the node that takes the command died or "
                    "left): trajectory dropped, robot stopped",
                    nodeName(), cmd_vel_publisher_.getTopic().c_str());
    stopRobot();
    return;
  }
  if (braking_)
  {
    brakeStep();
    return;
  }
  Pose2D pose;
  ros::Time pose_stamp;
  if (!lookUpPose(pose, pose_stamp))
  {
    // Hold the task but do not drive blind; ramp up from rest when the pose returns.
    controller_.holdWithoutPose(ros::Time::now().toSec());
    publishCommand(Twist2D{});
    publishState(ControllerOutput{}, "no_pose");
    return;
  }
  checkObstacles();
  const ControllerOutput output =
      controller_.update(pose, ros::Time::now().toSec(), pose_stamp.toSec());
  if (output.phase == ControlPhase::kTracking && -output.tracking.e1 > kMaxTrackingLag)
  {
    ROS_ERROR_NAMED(
        kLogName,
        "%s: the robot is %.2f m behind its reference robot (> %.2f m): the "
        "commands were not followed (cmd_vel not reaching the wheels, a stall, the pose "
        "lost); trajectory dropped, robot stopped",
        nodeName(), -output.tracking.e1, kMaxTrackingLag);
    stopRobot();
    return;
  }
  publishCommand(output.command);
  publishState(output, toString(output.phase));
  if (output.phase == ControlPhase::kReached || output.phase == ControlPhase::kIdle)
  {
    active_ = false;  // the zero just sent stops the robot; stay silent until the next task
    if (output.goal_reached)
      ROS_INFO_NAMED(kLogName, "%s: goal reached at (%.3f, %.3f, %.3f)", nodeName(), pose.x, pose.y,
                     pose.theta);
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
    ROS_WARN_THROTTLE_NAMED(
        kWarningPeriod, kLogName, "%s: scan on %s dropped: frame '%s' has no transform to '%s'%s%s",
        nodeName(), scan_subscriber_.getTopic().c_str(), msg->header.frame_id.c_str(),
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
    ROS_WARN_THROTTLE_NAMED(
        kWarningPeriod, kLogName, "%s: scan in '%s' dropped, no transform to '%s': %s", nodeName(),
        scan.header.frame_id.c_str(), node_params_.map_frame.c_str(), error.what());
    pending_scan_.reset();
    return;
  }
  LaserScanData data;
  data.laser = toPose2D(laser.transform);
  data.angle_min = scan.angle_min;
  data.angle_increment = scan.angle_increment;
  data.ranges = scan.ranges;
  data.range_min = scan.range_min;
  data.range_max = scan.range_max;
  const std::size_t cleared = scene_.addScan(data);
  if (cleared > 0)
  {
    ROS_INFO_THROTTLE_NAMED(kWarningPeriod, kLogName,
                            "%s: %zu marked obstacle cells seen through: cleared", nodeName(),
                            cleared);
    layer_dirty_ = true;  // published at most once per kLayerPublishPeriod
  }
  scan_stamp_ = scan.header.stamp;
  pending_scan_.reset();
}

void ControllerNode::onMap(const nav_msgs::OccupancyGrid& msg)
{
  try
  {
    scene_.setMap(fromMsg(msg));
    map_header_ = msg.header;
  }
  catch (const std::invalid_argument& error)
  {
    ROS_ERROR_NAMED(kLogName, "%s: /map refused, %s: %s", nodeName(),
                    scene_.map() ? "keeping the previous map" : "still no map", error.what());
  }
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
    ROS_WARN_THROTTLE_NAMED(kWarningPeriod, kLogName,
                            "%s: latest scan %.2f s old (> scan_timeout): waiting", nodeName(),
                            age);
  else
    cap = guard_.update(scene_.freeLength(*trajectory, controller_.trajectoryClock(),
                                          controller_.params().limits.max_linear_speed),
                        ros::Time::now().toSec());
  controller_.setReferenceSpeedCap(cap, guard_.params().deceleration);
  reportGuardState();
}

void ControllerNode::reportGuardState()
{
  if (guard_.state() == reported_guard_state_)
    return;
  reported_guard_state_ = guard_.state();
  ROS_INFO_NAMED(kLogName, "%s: obstacle check: %s", nodeName(),
                 toString(reported_guard_state_).c_str());
  std_msgs::String state;
  state.data = toString(reported_guard_state_);
  obstacle_state_publisher_.publish(state);
  if (reported_guard_state_ == GuardState::kBlocked)
    requestDetour();
}

void ControllerNode::requestDetour()
{
  // The layer keeps what earlier detours marked (one seen again from another side is still
  // there); a new /map starts it afresh.
  if (!scene_.markUnexplained())
  {
    ROS_WARN_NAMED(kLogName, "%s: blocked, but no /map to mark the obstacle in: waiting",
                   nodeName());
    return;
  }
  publishObstacleLayer();
  ROS_INFO_NAMED(kLogName,
                 "%s: blocked for %.1f s: %zu scan points marked on /obstacle_map for a detour",
                 nodeName(), ros::Time::now().toSec() - guard_.stoppedSince(),
                 scene_.unexplainedPoints().size());
}

void ControllerNode::publishObstacleLayer()
{
  if (!scene_.layer())
    return;
  obstacle_map_publisher_.publish(toMsg(*scene_.layer(), map_header_.frame_id, ros::Time::now()));
  layer_published_ = ros::Time::now();
  layer_dirty_ = false;
}

bool ControllerNode::onClearObstacles(std_srvs::Empty::Request& /*request*/,
                                      std_srvs::Empty::Response& /*response*/)
{
  if (!scene_.map())
  {
    ROS_INFO_NAMED(kLogName, "%s: clear_obstacles: no /map yet, nothing marked", nodeName());
    return true;
  }
  const std::size_t marked = scene_.clearLayer();
  publishObstacleLayer();
  ROS_INFO_NAMED(kLogName, "%s: clear_obstacles: %zu marked cells cleared, /obstacle_map = /map",
                 nodeName(), marked);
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
  ROS_INFO_NAMED(kLogName, "%s: brake: from v %.3f m/s, omega %.3f rad/s to rest", nodeName(),
                 last_command_.v, last_command_.omega);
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
    ROS_INFO_NAMED(kLogName, "%s: braked to rest", nodeName());
    return;
  }
  publishCommand(command);
  ControllerOutput output;
  output.command = command;
  publishState(output, "braking");
}

// A restarted cmd_mux or motor_driver would pass on the command of a task whose reference drove
// on while nothing took the command: the robot would lurch after it. kMaxTrackingLag catches that
// only once the lag has grown, and a respawn on a slow simulated clock can be quicker; the
// subscriber's connection closes at once when its process dies.
bool ControllerNode::commandTakerLeft()
{
  const bool has_taker = cmd_vel_publisher_.getNumSubscribers() > 0;
  const bool left = had_command_taker_ && !has_taker;
  had_command_taker_ = has_taker;
  return left;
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
    ROS_ERROR_THROTTLE_NAMED(kWarningPeriod, kLogName, "%s: non-finite command replaced by zero",
                             nodeName());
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
    state.trajectory_clock_rate = controller_.trajectoryClockRate();
  }
  state_publisher_.publish(state);
}

}  // namespace diff_drive_nav
