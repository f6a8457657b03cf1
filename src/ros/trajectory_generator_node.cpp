#include "diff_drive_nav/ros/trajectory_generator_node.h"

#include <geometry_msgs/PoseStamped.h>
#include <tf2/exceptions.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "diff_drive_nav/Trajectory.h"
#include "diff_drive_nav/core/braking.h"
#include "diff_drive_nav/core/message_age.h"
#include "diff_drive_nav/ros/clock.h"
#include "diff_drive_nav/ros/conversions.h"
#include "diff_drive_nav/ros/logging.h"
#include "diff_drive_nav/ros/parameters.h"
#include "diff_drive_nav/ros/trajectory_conversions.h"

namespace diff_drive_nav
{
namespace
{
constexpr char kLogName[] = "trajectory_generator";

/// A goal orientation whose quaternion is shorter than this has no yaw (e.g. all zeros): the
/// trajectory's own arriving heading is used instead.
constexpr double kMinQuaternionNorm = 1e-6;
/// Longest plan accepted [poses]: far beyond any planner's (one pose per 5 cm cell across a
/// 5 km map), so that a hostile 10^7-pose Path is refused before a spline is fitted to it.
constexpr std::size_t kMaxPlanPoses = 100000;
/// Hand-over (onPlan): the controller's ~state must be this recent [s] and name the
/// trajectory in force by its start time within kSameStartTime [s]; the reference must move
/// at least kMinHandoverSpeed [m/s] (else the plan starts from rest as any other); the plan's
/// first point must be within kMaxHandoverGap [m] of the hand-over point (the planner planned
/// from about there); plan points nearer than kMinHandoverSpacing [m] to it are dropped.
constexpr double kMaxStateAge = 0.5;
/// The braking (brakeThenPlan) takes a ~state up to this old [s]: the controller's clock on the
/// trajectory in force is extrapolated from it.
constexpr double kMaxBrakingStateAge = 2.0;
constexpr double kSameStartTime = 1e-6;
/// Above the creep the obstacle check leaves a reference it has stopped (the last centimetre of
/// its braking curve: 4.1 cm/s with config/controller.yaml's deceleration and latency): a
/// stopped or blocked robot starts its detour from rest. At 1 cm/s, a detour after a block was
/// handed over from a reference "moving" at its own 0.5 m/s velocity towards the post; the
/// corner check of that spline kept the node busy 13 s, and the goal was aborted.
constexpr double kMinHandoverSpeed = 0.05;
constexpr double kMaxHandoverGap = 0.5;
/// A plan from rest must start within this of the robot [m]: the planner planned from where it
/// stood, and it may have braked since (0.125 m from 0.5 m/s at 1 m/s^2). Farther, the plan is
/// older than the robot's last motion: a goal flood's plan, 4 s in the making, was started
/// from rest where the robot had been before it reached the previous goal, and the controller
/// drove it back there across a table's corner.
constexpr double kMaxFromRestGap = 0.3;
constexpr double kMinHandoverSpacing = 0.05;
/// Braking along the trajectory in force (brakeThenPlan): samples of the fit at most this far
/// apart [s]; the trajectory from rest after it is published this long before the braking ends
/// [s] (well within the controller's max_trajectory_age of 1 s).
constexpr double kBrakingSamplePeriod = 0.1;
constexpr double kDeferredLead = 0.5;
/// How often a deferred trajectory checks whether its time has come [s]: the controller's
/// control period.
constexpr double kDeferredCheckPeriod = 0.02;
/// A trajectory handed over this long [s] after its hand-over time (a slow corner check) is
/// not published: the reference brakes instead. Within it, the controller joins the new
/// trajectory that far along, at most a few millimetres off the old one; well within the
/// controller's max_trajectory_age (1 s), beyond which it refuses the trajectory as stale.
constexpr double kMaxHandoverOverrun = 0.5;

/// Whether the controller's ~state names the trajectory of this start time as the one it tracks.
bool tracksTrajectory(const ControllerState& state, const ros::Time& start_time)
{
  return std::abs((state.trajectory_start - start_time).toSec()) <= kSameStartTime;
}

bool isFinite(const geometry_msgs::Pose& pose)
{
  const auto& p = pose.position;
  const auto& q = pose.orientation;
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) && std::isfinite(q.x) &&
         std::isfinite(q.y) && std::isfinite(q.z) && std::isfinite(q.w);
}

double quaternionNorm(const geometry_msgs::Quaternion& q)
{
  return std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
}

/// ~path: the trajectory sampled every period, each pose stamped with the time it is reached.
nav_msgs::Path sampledPath(const SplineTrajectory& trajectory, const std::string& frame_id,
                           const ros::Time& start_time, double period)
{
  nav_msgs::Path path;
  path.header.frame_id = frame_id;
  path.header.stamp = start_time;
  if (trajectory.empty())
    return path;
  const auto intervals = static_cast<std::size_t>(std::ceil(trajectory.duration() / period));
  for (std::size_t k = 0; k <= intervals; ++k)
  {
    const double t = std::min(trajectory.duration(), period * static_cast<double>(k));
    geometry_msgs::PoseStamped pose;
    pose.header.frame_id = frame_id;
    pose.header.stamp = start_time + ros::Duration(t);
    pose.pose = toPoseMsg(trajectory.evaluate(t).pose());
    path.poses.push_back(pose);
  }
  return path;
}

/// Reads (robot limits from robot.yaml), validates and logs the node's parameters.
TrajectoryGeneratorParams loadTrajectoryGeneratorParams(const ros::NodeHandle& nh,
                                                        const ros::NodeHandle& private_nh)
{
  ParameterReader reader(nh, private_nh);
  TrajectoryGeneratorParams params;
  params.limits.max_linear_speed = reader.robot().max_linear_speed;
  params.limits.max_angular_speed = reader.robot().max_angular_speed;
  reader.read("max_acceleration", params.limits.max_acceleration, "m/s^2");
  reader.read("max_corner_rounds", params.corner_check.max_corner_rounds);
  reader.read("min_split_length", params.corner_check.min_split_length, "m");
  reader.read("corner_clearance_margin", params.corner_clearance_margin, "m");
  params.corner_check.clearance = reader.robot().robot_radius + params.corner_clearance_margin;
  reader.read("path_sample_period", params.path_sample_period, "s");
  reader.read("knot_spacing", params.knot_spacing, "m");
  reader.read("corner_length", params.corner_length, "m");
  reader.read("handover_lead", params.handover_lead, "s");
  reader.read("transform_timeout", params.transform_timeout, "s");
  reader.read("max_plan_age", params.max_plan_age, "s");
  reader.read("map_frame", params.map_frame);
  reader.read("robot_frame", params.robot_frame);
  reader.read("inflated_map_topic", params.inflated_map_topic);
  params.validate();
  reader.log(kLogName);
  return params;
}
}  // namespace

TrajectoryGeneratorNode::TrajectoryGeneratorNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh)
    : params_(loadTrajectoryGeneratorParams(nh, private_nh)), tf_listener_(tf_buffer_)
{
  // Latched: a controller started later still gets the trajectory in force.
  trajectory_publisher_ = nh.advertise<Trajectory>("trajectory", 1, true);
  path_publisher_ = private_nh.advertise<nav_msgs::Path>("path", 1, true);
  // The latched /plan a restarted generator is handed again may still be within
  // max_plan_age (a restart within a second of the plan); a plan made before this node
  // subscribed is such a replay; its start time must be a real one (ros/clock.h).
  waitForFirstClock(kLogName, "plans are checked for age only");
  started_ = ros::Time::now();
  map_subscriber_ =
      nh.subscribe(params_.inflated_map_topic, 1, &TrajectoryGeneratorNode::onInflatedMap, this);
  plan_subscriber_ = nh.subscribe("plan", 1, &TrajectoryGeneratorNode::onPlan, this);
  nh_ = nh;
  ros::NodeHandle state_nh(nh);
  state_nh.setCallbackQueue(&state_queue_);
  state_subscriber_ =
      state_nh.subscribe("controller/state", 1, &TrajectoryGeneratorNode::onControllerState, this);
  state_spinner_ = std::make_unique<ros::AsyncSpinner>(1, &state_queue_);
  state_spinner_->start();
}

void TrajectoryGeneratorNode::onControllerState(const ControllerState& state)
{
  const std::lock_guard<std::mutex> lock(state_mutex_);
  controller_state_ = state;
}

std::optional<ControllerState> TrajectoryGeneratorNode::latestControllerState() const
{
  const std::lock_guard<std::mutex> lock(state_mutex_);
  return controller_state_;
}

void TrajectoryGeneratorNode::publishDeferred(const ros::Time& now)
{
  if (!deferred_)
    return;
  // Not before: the controller refuses a trajectory that starts more than max_trajectory_age
  // ahead, and takes this one when the braking ends (or at once, if it has ended). Nor before
  // the controller has taken up the braking (its /trajectory subscription keeps one message: a
  // trajectory published right behind the braking could replace it unseen), unless the
  // braking's time is over.
  if ((deferred_->start_time - now).toSec() > kDeferredLead)
    return;
  const std::optional<ControllerState> state = latestControllerState();
  const bool braking_taken = state && tracksTrajectory(*state, deferred_->braking_start_time);
  if (!braking_taken && now < deferred_->start_time)
    return;
  const Deferred deferred = std::move(*deferred_);
  deferred_.reset();
  deferred_timer_.stop();
  const ros::Time start_time = std::max(now, deferred.start_time);
  ROS_INFO_NAMED(kLogName,
                 "%s: the braking along the trajectory in force ends in %.2f s: the plan from rest "
                 "there, %.2f s",
                 nodeName(), (deferred.start_time - now).toSec(), deferred.trajectory.duration());
  publish(deferred.trajectory, start_time, now);
}

bool TrajectoryGeneratorNode::brakeThenPlan(const std::vector<Eigen::Vector2d>& waypoints,
                                            double final_heading, const Handover& from,
                                            const ros::Time& now)
{
  // From the reference's own speed: a slowed one stops sooner.
  const SplineTrajectory braking =
      brakeAlong(last_trajectory_, from.clock, from.rate, params_.limits.max_acceleration,
                 kBrakingSamplePeriod);
  if (braking.empty())
    return false;
  const Eigen::Vector2d rest = braking.evaluate(braking.duration()).position;
  if (inflated_map_)
  {
    if (const auto blocked =
            firstBlockedPoint(braking, *inflated_map_, params_.limits.max_linear_speed,
                              params_.corner_check.clearance))
      ROS_WARN_NAMED(kLogName,
                     "%s: the braking along the trajectory in force is not clear at (%.2f, "
                     "%.2f) on the current map: the obstacle stop is the safety net",
                     nodeName(), blocked->x(), blocked->y());
  }
  // The braking first: the corner check of the plan from rest may take a while.
  const MotionPeaks peaks = trajectoryPeaks(braking);
  ROS_INFO_NAMED(kLogName,
                 "%s: the plan cannot be handed over from the moving reference: it brakes along "
                 "the trajectory in force (%.2f s, %.3f m/s^2 peak, to rest at (%.2f, %.2f)), "
                 "then the plan from rest there",
                 nodeName(), braking.duration(), peaks.acceleration, rest.x(), rest.y());
  const ros::Time braking_start = from.time;
  publish(braking, braking_start, now);
  // From the rest point back through the plan's first point (where the planner started, behind
  // the rest point), or straight to the farthest point of the plan in sight (shortcutFromRest:
  // going back made the spline loop round that point at a crawl, 1004 s for a plan in willow's
  // unknown terrain): the faster of the two. Without a map nothing is in sight but the plan's
  // second point (unchecked, as every edge is then).
  std::vector<std::vector<Eigen::Vector2d>> candidates(2, std::vector<Eigen::Vector2d>{rest});
  candidates[0].insert(candidates[0].end(), waypoints.begin(), waypoints.end());
  if (inflated_map_ && waypoints.size() >= 2)
    candidates[1] =
        shortcutFromRest(*inflated_map_, rest, waypoints, params_.corner_check.clearance);
  else if (waypoints.size() >= 2)
    candidates[1].insert(candidates[1].end(), waypoints.begin() + 1, waypoints.end());
  SplineTrajectory next;
  std::size_t next_waypoints = 0;
  for (const std::vector<Eigen::Vector2d>& candidate_points : candidates)
  {
    std::vector<Eigen::Vector2d> from_rest = {rest};
    for (std::size_t i = 1; i < candidate_points.size(); ++i)
      if ((candidate_points[i] - from_rest.back()).norm() >= kMinHandoverSpacing)
        from_rest.push_back(candidate_points[i]);
    // The goal stays the last point, whatever was dropped near it.
    if (from_rest.size() >= 2)
      from_rest.back() = waypoints.back();
    else if ((waypoints.back() - rest).norm() >= kMinWaypointSpacing)
      from_rest.push_back(waypoints.back());
    if (from_rest.size() < 2)
      continue;
    SplineTrajectory candidate =
        generate(densifyWaypoints(from_rest, params_.knot_spacing, params_.corner_length),
                 final_heading, Eigen::Vector2d::Zero(), nullptr);
    if (!candidate.empty() && (next.empty() || candidate.duration() < next.duration()))
    {
      next = std::move(candidate);
      next_waypoints = from_rest.size();
    }
  }
  ROS_INFO_NAMED(kLogName, "%s: the plan from rest after the braking: %zu waypoints, %.2f s",
                 nodeName(), next_waypoints, next.duration());
  if (!next.empty())
  {
    deferred_ = Deferred{next, braking_start + ros::Duration(braking.duration()), braking_start};
    deferred_timer_ =
        nh_.createTimer(ros::Duration(kDeferredCheckPeriod),
                        [this](const ros::TimerEvent&) { publishDeferred(ros::Time::now()); });
  }
  return true;
}

std::optional<TrajectoryGeneratorNode::Handover> TrajectoryGeneratorNode::handoverState(
    const ros::Time& now, double max_state_age) const
{
  const std::optional<ControllerState> latest = latestControllerState();
  if (last_trajectory_.empty() || !latest)
    return std::nullopt;
  const ControllerState& state = *latest;
  // The controller must be tracking this very trajectory, and have said so recently.
  if (state.phase != "tracking" || !tracksTrajectory(state, last_start_) ||
      (now - state.header.stamp).toSec() > max_state_age)
    return std::nullopt;
  // The clock runs at the rate the obstacle check leaves it: a reference it holds is at rest
  // where it waits, not moving on at the trajectory's own timing (taken as moving, the robot
  // held before a post was handed a braking into the post, and a plan from rest inside it).
  Handover handover;
  handover.rate = state.trajectory_clock_rate;
  if (!std::isfinite(handover.rate) || handover.rate < 0.0 || handover.rate > 1.0)
    return std::nullopt;
  handover.time = now + ros::Duration(params_.handover_lead);
  handover.clock =
      state.trajectory_clock + handover.rate * (handover.time - state.header.stamp).toSec();
  if (!std::isfinite(handover.clock) || handover.clock <= 0.0 ||
      handover.clock >= last_trajectory_.duration())
    return std::nullopt;
  handover.point = last_trajectory_.evaluate(handover.clock);
  if (handover.rate * handover.point.linear_speed < kMinHandoverSpeed)
    return std::nullopt;
  return handover;
}

void TrajectoryGeneratorNode::onInflatedMap(const nav_msgs::OccupancyGrid& map)
{
  if (!map.header.frame_id.empty() && map.header.frame_id != params_.map_frame)
  {
    ROS_ERROR_NAMED(kLogName, "%s: inflated map in frame '%s', not '%s': ignored", nodeName(),
                    map.header.frame_id.c_str(), params_.map_frame.c_str());
    return;
  }
  try
  {
    inflated_map_ = fromMsg(map);
    ROS_INFO_NAMED(kLogName, "%s: inflated map %d x %d cells at %.3f m/cell for the corner check",
                   nodeName(), inflated_map_->width(), inflated_map_->height(),
                   inflated_map_->resolution());
  }
  catch (const std::exception& error)
  {
    ROS_ERROR_NAMED(kLogName, "%s: inflated map ignored: %s", nodeName(), error.what());
  }
}

void TrajectoryGeneratorNode::onPlan(const nav_msgs::Path& plan)
{
  const ros::Time received = ros::Time::now();
  deferred_.reset();  // any plan (or cancel) replaces a trajectory still waiting for a braking
  deferred_timer_.stop();
  if (plan.poses.empty())
  {
    // A cancel is always safe, however old: it can only stop the robot.
    ROS_INFO_NAMED(kLogName, "%s: empty plan: trajectory cancelled", nodeName());
    publish(SplineTrajectory(), std::max(received, plan.header.stamp), received);
    return;
  }
  const std::string stale =
      stalenessError(plan.header.stamp.toSec(), received.toSec(), params_.max_plan_age);
  if (!stale.empty())
  {
    // Not cancelled either: the trajectory in force (if any) came from a newer plan.
    ROS_ERROR_THROTTLE_NAMED(kBadInputLogPeriod, kLogName, "%s: plan on %s refused, %s", nodeName(),
                             plan_subscriber_.getTopic().c_str(), stale.c_str());
    return;
  }
  const std::string replay = predatesError(plan.header.stamp.toSec(), started_.toSec());
  if (!replay.empty())
  {
    ROS_ERROR_THROTTLE_NAMED(kBadInputLogPeriod, kLogName, "%s: plan on %s refused, %s", nodeName(),
                             plan_subscriber_.getTopic().c_str(), replay.c_str());
    return;
  }
  try
  {
    if (plan.poses.size() > kMaxPlanPoses)
      throw std::invalid_argument(std::to_string(plan.poses.size()) + " poses, more than the " +
                                  std::to_string(kMaxPlanPoses) + " accepted");
    double final_heading = 0.0;
    std::vector<Eigen::Vector2d> waypoints = waypointsInMapFrame(plan, final_heading);
    // A plan while the robot moves: start from the reference's state at the hand-over time, so
    // position and velocity stay continuous (no braking to rest). The planner planned from
    // about there; its first point gives way to the reference's. The time after the plan's
    // transform, which may have been waited for.
    SplineTrajectory trajectory;
    bool handed_over = false;
    ros::Time start_time;
    const std::optional<Handover> moving = handoverState(ros::Time::now(), kMaxStateAge);
    const TrajectoryPoint handover = moving ? moving->point : TrajectoryPoint{};
    if (moving && (handover.position - waypoints.front()).norm() <= kMaxHandoverGap)
    {
      std::size_t first = 1;  // drop plan points the hand-over point has already passed
      while (first + 1 < waypoints.size() &&
             (waypoints[first] - handover.position).norm() < kMinHandoverSpacing)
        ++first;
      const Eigen::Vector2d ahead = waypoints[first] - handover.position;
      // A plan that turns back would make the spline loop out ahead of the robot, off the
      // plan: the robot brakes instead (the plan from rest, below).
      if (ahead.norm() >= kMinWaypointSpacing && ahead.dot(handover.velocity) > 0.0)
      {
        std::vector<Eigen::Vector2d> from_handover = {handover.position};
        from_handover.insert(from_handover.end(),
                             waypoints.begin() + static_cast<std::ptrdiff_t>(first),
                             waypoints.end());
        const double speed = handover.velocity.norm();
        const Eigen::Vector2d start_velocity =
            handover.velocity * std::min(1.0, params_.limits.max_linear_speed / speed);
        bool clean = true;
        trajectory =
            generate(densifyWaypoints(from_handover, params_.knot_spacing, params_.corner_length,
                                      /*from_rest=*/false),
                     final_heading, start_velocity, &clean);
        handed_over = clean && trajectory.evaluate(0.0).linear_speed >= kMinHandoverSpeed;
        const double overrun = (ros::Time::now() - moving->time).toSec();
        if (handed_over && overrun > kMaxHandoverOverrun)
        {
          ROS_WARN_NAMED(kLogName,
                         "%s: the trajectory from the moving reference was ready %.2f s after "
                         "its hand-over time (more than %.2f s): the reference brakes instead",
                         nodeName(), overrun, kMaxHandoverOverrun);
          handed_over = false;
        }
        else if (handed_over)
        {
          waypoints = from_handover;
          start_time = moving->time;
          trajectory = withMatchedAcceleration(trajectory, handover.acceleration);
        }
        else
          ROS_WARN_NAMED(kLogName,
                         "%s: no trajectory from the moving reference stays in free "
                         "space within the limits",
                         nodeName());
      }
    }
    // Not handed over while the reference moves: brake along the trajectory in force, never off
    // it, and start the plan from rest where the reference stops.
    // The state again, at the time now: a slow corner check above may have taken seconds. An
    // older ~state than a hand-over accepts still says the robot moves (a loaded machine
    // delivered the plan 0.56 s after the last state): it brakes along, not off, the trajectory.
    const ros::Time braking_now = ros::Time::now();
    if (!handed_over)
      if (const std::optional<Handover> braking_from =
              handoverState(braking_now, kMaxBrakingStateAge))
        if (brakeThenPlan(waypoints, final_heading, *braking_from, braking_now))
          return;
    if (!handed_over)
    {
      const std::string elsewhere = robotElsewhereError(waypoints.front());
      if (!elsewhere.empty())
      {
        // Not cancelled either: the trajectory in force (if any) is the robot's way.
        ROS_ERROR_NAMED(kLogName, "%s: plan on %s refused: %s", nodeName(),
                        plan_subscriber_.getTopic().c_str(), elsewhere.c_str());
        return;
      }
      trajectory =
          generate(densifyWaypoints(waypoints, params_.knot_spacing, params_.corner_length),
                   final_heading, Eigen::Vector2d::Zero(), nullptr);
      // From rest, it may start whenever: from the time it is ready (the controller refuses one
      // whose start a slow corner check left more than max_trajectory_age behind).
      start_time = std::max(ros::Time::now(), plan.header.stamp);
    }
    const MotionPeaks peaks = trajectoryPeaks(trajectory);
    ROS_INFO_NAMED(kLogName,
                   "%s: %zu waypoints -> %zu segments, %.2f s, peaks %.3f m/s, "
                   "%.3f rad/s, %.3f m/s^2%s",
                   nodeName(), waypoints.size(), trajectory.segmentCount(), trajectory.duration(),
                   peaks.linear_speed, peaks.angular_speed, peaks.acceleration,
                   handed_over ? ", handed over from the moving reference" : "");
    publish(trajectory, start_time, ros::Time::now());
  }
  catch (const std::exception& error)  // whatever the plan holds, the node keeps running
  {
    ROS_ERROR_NAMED(kLogName, "%s: plan rejected, previous trajectory cancelled: %s", nodeName(),
                    error.what());
    const ros::Time now = ros::Time::now();
    publish(SplineTrajectory(), std::max(now, plan.header.stamp), now);
  }
}

SplineTrajectory TrajectoryGeneratorNode::withMatchedAcceleration(
    const SplineTrajectory& trajectory, const Eigen::Vector2d& acceleration)
{
  // The reference's acceleration too (core/time_allocation.h): the spline from the hand-over
  // then continues the old one in position, velocity and acceleration, so |dv/dt| and the
  // feed-forward yaw rate do not jump. Every candidate stays within the limits; it must stay in
  // free space too (its free knot moves the first segments a little off the checked curve).
  auto in_free_space = [&](const SplineTrajectory& candidate)
  {
    if (!inflated_map_)
      return true;
    std::vector<Eigen::Vector2d> knots;
    for (std::size_t k = 0; k < candidate.knotTimes().size(); ++k)
      knots.push_back(candidate.waypoint(k));
    return findDeviations(candidate, knots, *inflated_map_, params_.limits.max_linear_speed,
                          params_.corner_check.clearance)
        .empty();
  };
  const StartAccelerationMatch match =
      matchStartAcceleration(trajectory, acceleration, params_.limits, in_free_space);
  if (match.matched_share < 1.0)
    ROS_INFO_NAMED(kLogName,
                   "%s: the reference's acceleration (%.3f, %.3f) m/s^2 is matched at the "
                   "hand-over by %.0f %% of its step (%.3f m/s^2 remain): a full match would "
                   "break a limit or leave free space",
                   nodeName(), acceleration.x(), acceleration.y(), 100.0 * match.matched_share,
                   (match.trajectory.evaluate(0.0).acceleration - acceleration).norm());
  return match.trajectory;
}

std::string TrajectoryGeneratorNode::robotElsewhereError(const Eigen::Vector2d& start) const
{
  geometry_msgs::TransformStamped robot;
  try
  {
    robot = tf_buffer_.lookupTransform(params_.map_frame, params_.robot_frame, ros::Time(0));
  }
  catch (const tf2::TransformException&)
  {
    return "";  // no robot pose (yet): nothing to compare with
  }
  const Eigen::Vector2d position(robot.transform.translation.x, robot.transform.translation.y);
  const double gap = (start - position).norm();
  if (gap <= kMaxFromRestGap)
    return "";
  std::ostringstream text;
  text.precision(3);
  text << "it starts from rest at (" << start.x() << ", " << start.y() << "), " << gap
       << " m from the robot at (" << position.x() << ", " << position.y() << "), more than "
       << kMaxFromRestGap
       << " m: made before the robot's last motion (replan from where it stands)";
  return text.str();
}

std::vector<Eigen::Vector2d> TrajectoryGeneratorNode::waypointsInMapFrame(
    const nav_msgs::Path& plan, double& final_heading)
{
  const std::string& frame =
      plan.header.frame_id.empty() ? params_.map_frame : plan.header.frame_id;
  geometry_msgs::TransformStamped to_map;
  to_map.transform.rotation.w = 1.0;
  if (frame != params_.map_frame)
  {
    try
    {
      to_map = tf_buffer_.lookupTransform(params_.map_frame, frame, plan.header.stamp,
                                          ros::Duration(params_.transform_timeout));
    }
    catch (const tf2::TransformException& error)
    {
      throw std::invalid_argument("plan in frame '" + frame + "' without a transform to '" +
                                  params_.map_frame + "': " + error.what());
    }
  }
  std::vector<Eigen::Vector2d> waypoints;
  waypoints.reserve(plan.poses.size());
  geometry_msgs::Pose in_map;
  for (std::size_t i = 0; i < plan.poses.size(); ++i)
  {
    if (!isFinite(plan.poses[i].pose))
      throw std::invalid_argument("plan pose " + std::to_string(i) + " is not finite");
    tf2::doTransform(plan.poses[i].pose, in_map, to_map);
    waypoints.emplace_back(in_map.position.x, in_map.position.y);
  }
  // The last pose is the goal. NaN marks "no goal yaw": generate() then settles at the
  // trajectory's arriving heading.
  final_heading = quaternionNorm(in_map.orientation) >= kMinQuaternionNorm
                      ? yawFromQuaternion(in_map.orientation)
                      : std::nan("");
  return waypoints;
}

SplineTrajectory TrajectoryGeneratorNode::generate(const std::vector<Eigen::Vector2d>& waypoints,
                                                   double final_heading,
                                                   const Eigen::Vector2d& start_velocity,
                                                   bool* clean)
{
  const bool has_goal_yaw = std::isfinite(final_heading);
  const double heading = has_goal_yaw ? final_heading : 0.0;
  SplineTrajectory trajectory;
  if (!inflated_map_)
  {
    if (!warned_without_map_)
      ROS_WARN_NAMED(kLogName,
                     "%s: no inflated map on %s yet: publishing without the corner "
                     "check",
                     nodeName(), params_.inflated_map_topic.c_str());
    warned_without_map_ = true;
    trajectory = fitTimedTrajectory(waypoints, heading, params_.limits, start_velocity);
  }
  else
  {
    const CollisionFreeFit fit = fitCollisionFreeTrajectory(
        waypoints, heading, params_.limits, *inflated_map_, params_.corner_check, start_velocity);
    if (fit.inserted_waypoints > 0)
      ROS_INFO_NAMED(kLogName, "%s: corner check inserted %zu waypoints in %d rounds", nodeName(),
                     fit.inserted_waypoints, fit.rounds);
    if (clean)
      *clean = fit.remaining.empty();
    if (!fit.remaining.empty() && !clean)
      ROS_WARN_NAMED(
          kLogName,
          "%s: trajectory still leaves free space in %zu segments (first "
          "at (%.2f, %.2f)) after the corner check; published anyway, it stays within one "
          "split of the plan's free edges",
          nodeName(), fit.remaining.size(), fit.remaining.front().point.x(),
          fit.remaining.front().point.y());
    trajectory = fit.trajectory;
  }
  if (has_goal_yaw)
    return trajectory;
  const double arriving = trajectory.evaluate(trajectory.duration()).heading;
  return SplineTrajectory(trajectory.x(), trajectory.y(), arriving);
}

void TrajectoryGeneratorNode::publish(const SplineTrajectory& trajectory,
                                      const ros::Time& start_time, const ros::Time& from)
{
  trajectory_publisher_.publish(toMsg(trajectory, params_.map_frame, start_time));
  nav_msgs::Path path =
      sampledPath(trajectory, params_.map_frame, start_time, params_.path_sample_period);
  const std::optional<ControllerState> latest = latestControllerState();
  if (!trajectory.empty() && !last_trajectory_.empty() && start_time > from && latest)
  {
    // The stretch of the trajectory in force the robot still drives before the hand-over.
    const ControllerState& state = *latest;
    const double clock = state.trajectory_clock + (from - state.header.stamp).toSec();
    const double lead = (start_time - from).toSec();
    std::vector<geometry_msgs::PoseStamped> before;
    for (double t = 0.0; t < lead; t += params_.path_sample_period)
    {
      geometry_msgs::PoseStamped pose;
      pose.header.frame_id = params_.map_frame;
      pose.header.stamp = from + ros::Duration(t);
      pose.pose = toPoseMsg(last_trajectory_.evaluate(clock + t).pose());
      before.push_back(pose);
    }
    path.poses.insert(path.poses.begin(), before.begin(), before.end());
    path.header.stamp = from;
  }
  path_publisher_.publish(path);
  last_trajectory_ = trajectory;
  last_start_ = start_time;
}

}  // namespace diff_drive_nav
