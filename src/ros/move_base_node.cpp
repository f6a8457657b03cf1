#include "diff_drive_nav/ros/move_base_node.h"

#include <tf2_geometry_msgs/tf2_geometry_msgs.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <thread>

#include "diff_drive_nav/NavigationProgress.h"
#include "diff_drive_nav/PlanPath.h"
#include "diff_drive_nav/core/exploration.h"
#include "diff_drive_nav/core/validation.h"
#include "diff_drive_nav/ros/conversions.h"
#include "diff_drive_nav/ros/logging.h"

namespace diff_drive_nav
{
namespace
{
constexpr char kLogName[] = "move_base";

/// A detour or recovery waits this long at most for the controller's new /obstacle_map [s].
constexpr double kObstacleMapWait = 1.0;
/// The planner must plan on the newest /obstacle_map: how long a plan is retried until its
/// map_stamp is that one's [s], and how often [s].
constexpr double kMapStampWait = 2.0;
constexpr double kMapStampRetry = 0.05;
/// Plan poses closer than this are one [m].
constexpr double kSamePosition = 1e-3;
/// How long a planning thread waits for the planner's service to appear [s].
constexpr double kServiceWait = 10.0;

/// "2.5 s"-style seconds for the status texts.
std::string seconds(double value)
{
  std::ostringstream text;
  text << value << " s";
  return text.str();
}

std::string formatXY(double x, double y)
{
  std::ostringstream text;
  text.precision(2);
  text << std::fixed << "(" << x << ", " << y << ")";
  return text.str();
}

Quaternion toQuaternion(const geometry_msgs::Quaternion& q)
{
  return {q.x, q.y, q.z, q.w};
}

}  // namespace

NavigationServerParams loadNavigationServerParams(ParameterReader& reader)
{
  NavigationServerParams p;
  reader.read("global_frame", p.global_frame);
  reader.read("robot_frame", p.robot_frame);
  reader.read("feedback_rate", p.feedback_rate, "Hz");
  reader.read("transform_timeout", p.transform_timeout, "s");
  reader.read("plan_timeout", p.plan_timeout, "s");
  reader.read("controller_timeout", p.controller_timeout, "s");
  reader.read("pose_timeout", p.pose_timeout, "s");
  reader.read("max_blocked_time", p.max_blocked_time, "s");
  reader.read("brake_timeout", p.brake_timeout, "s");
  reader.read("waypoint_tolerance", p.waypoint_tolerance, "m");
  reader.read("replan_on_map_update", p.replan_on_map_update);
  p.validate();
  return p;
}

MoveBaseNode::MoveBaseNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh)
    : MoveBaseNode(nh, private_nh, ParameterReader(nh, private_nh))
{
}

MoveBaseNode::MoveBaseNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh, ParameterReader reader)
    : params_(loadNavigationServerParams(reader)),
      tf_listener_(tf_buffer_),
      // The action names move_base clients use: move_base and, for the waypoints,
      // move_base/follow_waypoints (resolved in the node's namespace).
      move_base_server_(nh, "move_base", false),
      waypoint_server_(nh, "move_base/follow_waypoints", false)
{
  planner_service_ = "prm_planner/plan_path";
  reader.read("planner_service", planner_service_);
  requireNonEmpty("planner_service", planner_service_, "a service");
  std::string controller = "controller";
  reader.read("controller", controller);
  requireNonEmpty("controller", controller, "the controller node");
  // The replanning inputs (read whether or not replan_on_map_update uses them, so that the one
  // log line shows every parameter).
  std::string inflated_map_topic = "prm_planner/inflated_map";
  std::string trajectory_path_topic = "trajectory_generator/path";
  reader.read("inflated_map_topic", inflated_map_topic);
  reader.read("trajectory_path_topic", trajectory_path_topic);
  requireNonEmpty("inflated_map_topic", inflated_map_topic, "a topic");
  requireNonEmpty("trajectory_path_topic", trajectory_path_topic, "a topic");
  brake_service_ = nh.resolveName(controller + "/brake");
  clear_service_ = nh.resolveName(controller + "/clear_obstacles");
  planner_service_ = nh.resolveName(planner_service_);
  reader.note("resolved_planner_service", planner_service_, "");
  reader.note("resolved_controller", nh.resolveName(controller), "");
  reader.log(kLogName);

  plan_publisher_ = nh.advertise<nav_msgs::Path>("plan", 1, true);
  current_goal_publisher_ =
      private_nh.advertise<geometry_msgs::PoseStamped>("current_goal", 1, true);
  progress_publisher_ = private_nh.advertise<NavigationProgress>("progress", 10);
  action_goal_publisher_ = nh.advertise<move_base_msgs::MoveBaseActionGoal>("move_base/goal", 1);
  controller_goal_publisher_ = nh.advertise<geometry_msgs::PoseStamped>(controller + "/goal", 1);
  state_subscriber_ = nh.subscribe(controller + "/state", 10, &MoveBaseNode::onState, this);
  obstacle_state_subscriber_ =
      nh.subscribe(controller + "/obstacle_state", 10, &MoveBaseNode::onObstacleState, this);
  obstacle_map_subscriber_ = nh.subscribe("obstacle_map", 1, &MoveBaseNode::onObstacleMap, this);
  clear_costmaps_service_ =
      private_nh.advertiseService("clear_costmaps", &MoveBaseNode::onClearCostmaps, this);

  if (params_.replan_on_map_update)
  {
    inflated_map_subscriber_ =
        nh.subscribe(inflated_map_topic, 1, &MoveBaseNode::onInflatedMap, this);
    trajectory_path_subscriber_ =
        nh.subscribe(trajectory_path_topic, 1, &MoveBaseNode::onTrajectoryPath, this);
    ROS_INFO_NAMED(kLogName,
                   "%s: replans when a new map on %s blocks the rest of the trajectory (%s)",
                   nodeName(), inflated_map_subscriber_.getTopic().c_str(),
                   trajectory_path_subscriber_.getTopic().c_str());
  }

  move_base_server_.registerGoalCallback([this] { onMoveBaseGoal(); });
  move_base_server_.registerPreemptCallback([this] { onMoveBasePreempt(); });
  waypoint_server_.registerGoalCallback([this] { onWaypointsGoal(); });
  waypoint_server_.registerPreemptCallback([this] { onWaypointsPreempt(); });
  move_base_server_.start();
  waypoint_server_.start();
  // As move_base: a goal on /move_base_simple/goal (rviz) becomes a goal of the action.
  simple_goal_subscriber_ =
      nh.subscribe("move_base_simple/goal", 1, &MoveBaseNode::onSimpleGoal, this);
  timer_ = nh.createTimer(ros::Duration(1.0 / params_.feedback_rate), &MoveBaseNode::onTimer, this);
}

MoveBaseNode::~MoveBaseNode()
{
  // A planning thread still running holds its own job and strings only.
  timer_.stop();
}

// --- goals ------------------------------------------------------------------------------------

void MoveBaseNode::onMoveBaseGoal()
{
  const auto goal = move_base_server_.acceptNewGoal();
  if (waypoint_server_.isActive())
  {
    FollowWaypointsResult result;
    result.waypoints_reached = counter_ ? static_cast<std::uint32_t>(counter_->passed()) : 0;
    result.failed_waypoint = -1;
    waypoint_server_.setPreempted(result, "preempted by a new move_base goal");
  }
  if (noteGoal(ros::names::resolve("move_base/goal"), action_goal_window_, action_goals_in_window_))
    ROS_INFO_NAMED(kLogName, "%s: new goal (%.3f, %.3f) in '%s'", nodeName(),
                   goal->target_pose.pose.position.x, goal->target_pose.pose.position.y,
                   goal->target_pose.header.frame_id.c_str());
  startTask(Kind::kMoveBase, {goal->target_pose});
}

void MoveBaseNode::onWaypointsGoal()
{
  const auto goal = waypoint_server_.acceptNewGoal();
  if (move_base_server_.isActive())
    move_base_server_.setPreempted(move_base_msgs::MoveBaseResult(),
                                   "preempted by a new follow_waypoints goal");
  ROS_INFO_NAMED(kLogName, "%s: new follow_waypoints goal of %zu waypoints", nodeName(),
                 goal->waypoints.size());
  startTask(Kind::kWaypoints, goal->waypoints);
}

void MoveBaseNode::onMoveBasePreempt()
{
  // A new goal preempts the running one without stopping: its goal callback follows.
  if (move_base_server_.isNewGoalAvailable() || kind_ != Kind::kMoveBase)
    return;
  cancel();
}

void MoveBaseNode::onWaypointsPreempt()
{
  if (waypoint_server_.isNewGoalAvailable() || kind_ != Kind::kWaypoints)
    return;
  cancel();
}

bool MoveBaseNode::noteGoal(const std::string& topic, ros::WallTime& window_start, int& count)
{
  const ros::WallTime now = ros::WallTime::now();
  if ((now - window_start).toSec() >= 1.0)
  {
    window_start = now;
    count = 0;
  }
  if (++count <= kMaxGoalRate)
    return true;
  ROS_WARN_THROTTLE_NAMED(
      kBadInputLogPeriod, kLogName,
      "%s: goal flood on %s: more than %d goals within a second; each one "
      "preempts the last and only the latest is planned (one planning at a time)",
      nodeName(), topic.c_str(), kMaxGoalRate);
  return false;
}

void MoveBaseNode::onSimpleGoal(const geometry_msgs::PoseStamped& goal)
{
  noteGoal(simple_goal_subscriber_.getTopic(), simple_goal_window_, simple_goals_in_window_);
  move_base_msgs::MoveBaseActionGoal action_goal;
  action_goal.header.stamp = ros::Time::now();
  action_goal.goal_id.stamp = action_goal.header.stamp;
  action_goal.goal_id.id = "move_base_simple/goal-" + std::to_string(++simple_goal_count_);
  action_goal.goal.target_pose = goal;
  action_goal_publisher_.publish(action_goal);
}

std::string MoveBaseNode::describeGoal(std::size_t index) const
{
  const geometry_msgs::PoseStamped& goal = goals_[index];
  const std::string where = formatXY(goal.pose.position.x, goal.pose.position.y);
  if (kind_ == Kind::kWaypoints)
    return "waypoint " + std::to_string(index) + " " + where;
  return "goal " + where;
}

void MoveBaseNode::startTask(Kind kind, const std::vector<geometry_msgs::PoseStamped>& goals)
{
  kind_ = kind;
  goals_ = goals;
  goals_global_.clear();
  job_.reset();
  replan_pending_ = false;
  replanning_untaken_ = replanned_untaken_ = false;
  no_pose_since_ = ros::Time();
  counter_.reset();
  budget_.emplace(params_.max_blocked_time);
  controller_replans_ = 0;
  if (goals_.empty())
  {
    abort("follow_waypoints goal without waypoints", -1);
    return;
  }
  std::vector<Pose2D> waypoints;
  for (std::size_t i = 0; i < goals_.size(); ++i)
  {
    const geometry_msgs::PoseStamped& goal = goals_[i];
    const auto& p = goal.pose.position;
    std::string problem = positionProblem(p.x, p.y, p.z);
    if (problem.empty())
      problem = quaternionProblem(toQuaternion(goal.pose.orientation));
    if (!problem.empty())
    {
      abort(describeGoal(i) + " rejected: " + problem, static_cast<int>(i));
      return;
    }
    geometry_msgs::PoseStamped normalised = goal;
    const double yaw = yawOfValidQuaternion(toQuaternion(goal.pose.orientation));
    normalised.pose.orientation = quaternionFromYaw(yaw);
    normalised.pose.position.z = 0.0;
    const std::string& frame = goal.header.frame_id;
    if (!frame.empty() && frame != params_.global_frame)
    {
      std::string error;
      if (!tf_buffer_.canTransform(params_.global_frame, frame, ros::Time(0),
                                   ros::Duration(params_.transform_timeout), &error))
      {
        abort(describeGoal(i) + " rejected: unknown frame '" + frame + "' (no transform to '" +
                  params_.global_frame + "': " + error + ")",
              static_cast<int>(i));
        return;
      }
      normalised.header.stamp = ros::Time(0);  // the latest transform: goals are given "now"
      normalised = tf_buffer_.transform(normalised, params_.global_frame);
    }
    normalised.header.frame_id = params_.global_frame;
    normalised.header.stamp = ros::Time::now();
    goals_global_.push_back(normalised);
    waypoints.push_back(toPose2D(normalised.pose));
  }
  counter_.emplace(waypoints, params_.waypoint_tolerance);
  publishCurrentGoal();
  startPlanning(0, "");
}

void MoveBaseNode::startPlanning(std::size_t first, const std::string& context)
{
  replan_is_detour_ = false;
  job_ = std::make_shared<PlanJob>();
  job_started_ = ros::Time::now();
  plan_context_ = context;
  phase_ = Phase::kPlanning;
  publishProgress("planning", "");
  launchPlanning(first);
}

void MoveBaseNode::launchPlanning(std::size_t first)
{
  if (planning_threads_->load() > 0)
  {
    planning_deferred_ = true;  // onTimer starts it once the running thread is done
    deferred_first_ = first;
    return;
  }
  planning_deferred_ = false;
  geometry_msgs::PoseStamped start;
  start.header.frame_id = params_.robot_frame;  // the origin of base_link: the robot's pose
  start.pose.orientation.w = 1.0;
  job_started_ = ros::Time::now();
  ++*planning_threads_;
  std::thread(&MoveBaseNode::planLegs, job_, planner_service_, start, goals_global_, first,
              std::max(obstacle_map_stamp_, map_update_stamp_), params_.plan_timeout,
              planning_threads_)
      .detach();
}

void MoveBaseNode::planLegs(std::shared_ptr<PlanJob> job, std::string service,
                            geometry_msgs::PoseStamped start,
                            std::vector<geometry_msgs::PoseStamped> goals, std::size_t first,
                            ros::Time required_map_stamp, double timeout,
                            std::shared_ptr<std::atomic<int>> threads)
{
  struct Count
  {
    std::shared_ptr<std::atomic<int>> threads;
    ~Count() { --*threads; }
  } count{std::move(threads)};
  // A thread of its own: a query that grows the roadmap to max_samples may take seconds, and
  // the server keeps answering cancels and publishing feedback meanwhile.
  if (!ros::service::waitForService(service, ros::Duration(std::min(timeout, kServiceWait))))
  {
    job->reason = "the planner's service " + service + " is not available";
    job->done = true;
    return;
  }
  nav_msgs::Path path;
  for (std::size_t i = first; i < goals.size(); ++i)
  {
    PlanPath srv;
    srv.request.start = start;
    srv.request.goal = goals[i];
    const ros::WallTime give_up = ros::WallTime::now() + ros::WallDuration(kMapStampWait);
    for (;;)
    {
      if (!ros::service::call(service, srv))
      {
        job->reason = "the planner's service " + service + " failed";
        job->failed_waypoint = static_cast<int>(i);
        job->done = true;
        return;
      }
      // A plan on an older map than the newest /obstacle_map would ignore the obstacle.
      if (srv.response.map_stamp >= required_map_stamp || ros::WallTime::now() > give_up ||
          !ros::ok())
        break;
      ros::WallDuration(kMapStampRetry).sleep();
    }
    if (!srv.response.success)
    {
      job->reason = srv.response.reason.empty() ? "no plan" : srv.response.reason;
      job->failed_waypoint = static_cast<int>(i);
      job->done = true;
      return;
    }
    // The legs share their ends: each waypoint once, and no pose on top of the previous one (a
    // waypoint where the robot stands), which the trajectory generator would reject.
    for (const auto& pose : srv.response.plan.poses)
    {
      if (!path.poses.empty() &&
          std::hypot(pose.pose.position.x - path.poses.back().pose.position.x,
                     pose.pose.position.y - path.poses.back().pose.position.y) < kSamePosition)
      {
        path.poses.back().pose.orientation = pose.pose.orientation;
        continue;
      }
      path.poses.push_back(pose);
    }
    path.header.frame_id = srv.response.plan.header.frame_id;
    start = goals[i];
  }
  job->path = path;
  job->success = true;
  job->done = true;
}

void MoveBaseNode::onPlanDone(const PlanJob& job)
{
  job_.reset();
  if (!job.success && replan_is_detour_ && budget_ && budget_->recoverNow(ros::Time::now().toSec()))
  {
    // No way around the marked obstacle: the recovery (forget the marks, replan once).
    ROS_WARN_NAMED(kLogName, "%s: no detour (%s): clearing the obstacles and replanning once",
                   nodeName(), job.reason.c_str());
    clearObstacles();
    requestReplan("recovery (obstacles cleared) after a detour found no path: " + job.reason,
                  false);
    phase_ = Phase::kDriving;
    return;
  }
  if (!job.success)
  {
    std::string text = job.reason;
    if (kind_ == Kind::kWaypoints && job.failed_waypoint >= 0 &&
        static_cast<std::size_t>(job.failed_waypoint) < goals_.size())
      text = describeGoal(static_cast<std::size_t>(job.failed_waypoint)) + ": " + text;
    abort(plan_context_.empty() ? "no plan: " + text : plan_context_ + ": no plan: " + text,
          job.failed_waypoint);
    return;
  }
  const bool replan_of_untaken = replanning_untaken_;
  replanning_untaken_ = false;
  if (job.path.poses.size() < 2)
  {
    // The goal is where the robot stands (a turn on the spot): no trajectory to lay, the
    // controller's point-to-point law turns it to the goal heading.
    geometry_msgs::PoseStamped goal = goals_global_.back();
    goal.header.stamp = ros::Time::now();
    plan_stamp_ = goal.header.stamp;
    point_goal_ = true;
    awaiting_idle_ = false;
    controller_goal_publisher_.publish(goal);
  }
  else
  {
    point_goal_ = false;
    replanned_untaken_ = replan_of_untaken;
    publishPlan(job.path);
  }
  phase_ = Phase::kDriving;
  no_pose_since_ = ros::Time();
  if (point_goal_)
    ROS_INFO_NAMED(kLogName,
                   "%s: the robot stands on the goal: sent to the controller as a point goal",
                   nodeName());
  else
    ROS_INFO_NAMED(kLogName, "%s: plan of %zu poses published%s%s", nodeName(),
                   job.path.poses.size(), plan_context_.empty() ? "" : " for ",
                   plan_context_.c_str());
}

void MoveBaseNode::publishPlan(const nav_msgs::Path& path)
{
  nav_msgs::Path plan = path;
  plan.header.frame_id = params_.global_frame;
  plan.header.stamp = ros::Time::now();
  for (auto& pose : plan.poses)
    pose.header = plan.header;
  plan_stamp_ = plan.header.stamp;
  awaiting_idle_ = false;  // a new plan: no empty one after it
  plan_publisher_.publish(plan);
}

// --- following the controller -----------------------------------------------------------------

void MoveBaseNode::onState(const ControllerState& state)
{
  state_ = state;
  state_silence_.heard(ros::Time::now().toSec(), ros::WallTime::now().toSec());
  if (state.phase == "idle" && awaiting_idle_)
  {
    // Braked to rest: the latched /plan (and so /trajectory) must not drive it again.
    emptyPlan("cancelled: the robot braked to rest");
  }
  if (phase_ == Phase::kDriving)
    checkDriving();
}

void MoveBaseNode::checkDriving()
{
  const ros::Time now = ros::Time::now();
  // A trajectory task: the controller follows the /trajectory of our plan; a point goal: it
  // reports a ~goal task (no trajectory) since the goal was sent.
  const bool started =
      state_ &&
      (point_goal_ ? state_->trajectory_stamp.isZero() && state_->header.stamp >= plan_stamp_ &&
                         state_->phase != "idle"
                   : !state_->trajectory_stamp.isZero() && state_->trajectory_stamp >= plan_stamp_);
  if (!started)
  {
    const double waited = (now - plan_stamp_).toSec();
    if (!point_goal_ && !replanned_untaken_ && !replan_pending_ &&
        waited > 0.5 * params_.controller_timeout)
    {
      // The trajectory of the plan was lost on its way (seen once in a test), or the generator
      // refused the plan: one from rest that starts away from the robot, which has moved since
      // the plan was made (a loaded machine). The same poses once more would meet the same
      // refusal; a plan from where the robot is now does not. Once: if that plan is not taken
      // up either, the goal ends as a controller fault (a dead generator).
      ROS_WARN_NAMED(kLogName,
                     "%s: the controller has not taken up the plan's trajectory after %.1f s: "
                     "planning once more from the robot's pose",
                     nodeName(), waited);
      replanning_untaken_ = true;
      requestReplan("replanning a plan whose trajectory the controller had not taken up", false);
      return;
    }
    if (waited > params_.controller_timeout)
      abort("controller fault: no trajectory followed within controller_timeout = " +
            seconds(params_.controller_timeout) +
            " of the plan (are trajectory_generator and controller running?)");
    return;
  }
  // Silent on both clocks (core/navigation_goal.h): move_base is not in the simulator's
  // lockstep, so at a high real_time_factor a few tenths of a second without being scheduled
  // are seconds of simulated time from a controller that is alive.
  if (state_silence_.silentFor(params_.controller_timeout, now.toSec(),
                               ros::WallTime::now().toSec()))
  {
    abort("controller fault: no ~state from the controller for more than controller_timeout = " +
          seconds(params_.controller_timeout));
    return;
  }
  const ControllerState& state = *state_;
  if (state.phase == "reached" && state.goal_reached)
  {
    succeed();
    return;
  }
  if (state.phase == "idle")
  {
    // The controller drops a trajectory it could not follow (a restarted cmd_mux or
    // driver, a machine too loaded to keep the pose fresh): plan again from where the robot is,
    // a bounded number of times.
    if (replan_pending_)
      return;  // asked already; the idle state stands until the new trajectory
    if (controller_replans_ < kMaxControllerReplans)
    {
      ++controller_replans_;
      ROS_WARN_NAMED(kLogName,
                     "%s: the controller stopped the task short of the goal: replanning from "
                     "the robot's pose (%d of %d)",
                     nodeName(), controller_replans_, kMaxControllerReplans);
      requestReplan("replanning after the controller stopped the task", false);
      return;
    }
    abort("the controller stopped the task (its trajectory was cancelled or rejected)");
    return;
  }
  if (state.phase == "no_pose")
  {
    if (no_pose_since_.isZero())
      no_pose_since_ = now;
    else if ((now - no_pose_since_).toSec() > params_.pose_timeout)
    {
      abort("pose lost: the controller has had no " + params_.global_frame + " -> " +
            params_.robot_frame +
            " pose for more than pose_timeout = " + seconds(params_.pose_timeout));
      return;
    }
  }
  else
    no_pose_since_ = ros::Time();
  geometry_msgs::PoseStamped robot;
  if (counter_ && robotPose(params_.global_frame, robot))
  {
    const std::size_t before = counter_->passed();
    if (counter_->update(robot.pose.position.x, robot.pose.position.y) != before)
    {
      ROS_INFO_NAMED(kLogName, "%s: waypoint %zu passed", nodeName(), counter_->passed() - 1);
      publishCurrentGoal();
    }
  }
  checkObstacles(now);
}

void MoveBaseNode::onObstacleState(const std_msgs::String& state)
{
  const bool turned_blocked = state.data == "blocked" && obstacle_state_ != "blocked";
  obstacle_state_ = state.data;
  if (phase_ != Phase::kDriving || !turned_blocked)
    return;
  // The controller marks the obstacle on /obstacle_map as it turns blocked: replan around it
  // once the planner has that map (what prm_planner does for its own goals).
  ROS_INFO_NAMED(kLogName, "%s: blocked by an obstacle: replanning around it", nodeName());
  requestReplan("detour around an obstacle", true);
}

void MoveBaseNode::requestReplan(const std::string& context, bool detour)
{
  replan_pending_ = true;
  replan_context_ = context;
  replan_next_is_detour_ = detour;
  replan_map_count_ = obstacle_map_count_;
  replan_requested_ = ros::Time::now();
}

void MoveBaseNode::onObstacleMap(const nav_msgs::OccupancyGrid::ConstPtr& map)
{
  ++obstacle_map_count_;
  obstacle_map_stamp_ = map->header.stamp;
}

void MoveBaseNode::checkObstacles(const ros::Time& now)
{
  if (!budget_)
    return;
  budget_->update(obstacle_state_ == "stopped" || obstacle_state_ == "blocked", now.toSec());
  if (budget_->giveUp(now.toSec()))
  {
    geometry_msgs::PoseStamped robot;
    const bool known = robotPose(params_.global_frame, robot);
    abort("blocked by an obstacle for more than max_blocked_time = " +
          seconds(params_.max_blocked_time) +
          (known ? " near " + formatXY(robot.pose.position.x, robot.pose.position.y) : "") +
          "; the recovery (obstacles cleared, goal replanned once) did not free the way");
    return;
  }
  if (budget_->recover(now.toSec()))
  {
    ROS_WARN_NAMED(kLogName,
                   "%s: stopped by obstacles for more than %.1f s: clearing them and replanning",
                   nodeName(), params_.max_blocked_time);
    clearObstacles();
    requestReplan("recovery (obstacles cleared) after max_blocked_time", false);
  }
}

void MoveBaseNode::succeed()
{
  if (counter_)
    counter_->reachedAll();
  ROS_INFO_NAMED(kLogName, "%s: goal reached", nodeName());
  if (kind_ == Kind::kMoveBase && move_base_server_.isActive())
    move_base_server_.setSucceeded(move_base_msgs::MoveBaseResult(), "goal reached");
  if (kind_ == Kind::kWaypoints && waypoint_server_.isActive())
  {
    FollowWaypointsResult result;
    result.waypoints_reached = static_cast<std::uint32_t>(goals_.size());
    result.failed_waypoint = -1;
    waypoint_server_.setSucceeded(result,
                                  "all " + std::to_string(goals_.size()) + " waypoints reached");
  }
  publishProgress("succeeded", "goal reached");
  phase_ = Phase::kIdle;
  kind_ = Kind::kNone;
}

void MoveBaseNode::abort(const std::string& text, int failed_waypoint)
{
  ROS_WARN_NAMED(kLogName, "%s: goal aborted: %s", nodeName(), text.c_str());
  if (kind_ == Kind::kMoveBase && move_base_server_.isActive())
    move_base_server_.setAborted(move_base_msgs::MoveBaseResult(), text);
  if (kind_ == Kind::kWaypoints && waypoint_server_.isActive())
  {
    FollowWaypointsResult result;
    result.waypoints_reached = counter_ ? static_cast<std::uint32_t>(counter_->passed()) : 0;
    result.failed_waypoint = failed_waypoint;
    waypoint_server_.setAborted(result, text);
  }
  publishProgress("aborted", text);
  job_.reset();
  replan_pending_ = false;
  phase_ = Phase::kIdle;
  kind_ = Kind::kNone;
  // Whatever an earlier goal left driving stops: nothing moves after a rejected goal.
  stopRobot();
}

void MoveBaseNode::cancel()
{
  ROS_INFO_NAMED(kLogName, "%s: goal cancelled: braking to rest", nodeName());
  job_.reset();
  replan_pending_ = false;
  phase_ = Phase::kBraking;
  brake_started_ = ros::Time::now();
  publishProgress("braking", "");
  stopRobot();
}

void MoveBaseNode::finishPreempted(const std::string& text)
{
  ROS_INFO_NAMED(kLogName, "%s: goal preempted: %s", nodeName(), text.c_str());
  if (kind_ == Kind::kMoveBase && move_base_server_.isActive())
    move_base_server_.setPreempted(move_base_msgs::MoveBaseResult(), text);
  if (kind_ == Kind::kWaypoints && waypoint_server_.isActive())
  {
    FollowWaypointsResult result;
    result.waypoints_reached = counter_ ? static_cast<std::uint32_t>(counter_->passed()) : 0;
    result.failed_waypoint = -1;
    waypoint_server_.setPreempted(result, text);
  }
  publishProgress("preempted", text);
  phase_ = Phase::kIdle;
  kind_ = Kind::kNone;
}

void MoveBaseNode::stopRobot()
{
  std_srvs::Empty srv;
  if (ros::service::call(brake_service_, srv))
  {
    awaiting_idle_ = true;  // the controller's next "idle" empties /plan
    return;
  }
  // No controller to brake: an empty /plan cancels whatever trajectory is left.
  ROS_WARN_NAMED(kLogName, "%s: %s not available: /plan emptied instead", nodeName(),
                 brake_service_.c_str());
  emptyPlan("cancelled; the controller's brake was not available, /plan emptied");
}

void MoveBaseNode::emptyPlan(const std::string& braking_text)
{
  awaiting_idle_ = false;
  nav_msgs::Path empty;
  empty.header.frame_id = params_.global_frame;
  empty.header.stamp = ros::Time::now();
  plan_publisher_.publish(empty);
  if (phase_ == Phase::kBraking)
    finishPreempted(braking_text);
}

bool MoveBaseNode::clearObstacles()
{
  std_srvs::Empty srv;
  if (ros::service::call(clear_service_, srv))
    return true;
  ROS_WARN_NAMED(kLogName, "%s: %s not available: no obstacles cleared", nodeName(),
                 clear_service_.c_str());
  return false;
}

bool MoveBaseNode::onClearCostmaps(std_srvs::Empty::Request& /*request*/,
                                   std_srvs::Empty::Response& /*response*/)
{
  ROS_INFO_NAMED(kLogName, "%s: clear_costmaps: clearing the marked obstacles", nodeName());
  return clearObstacles();
}

// --- map updates -------------------------------------------------------------------

void MoveBaseNode::onInflatedMap(const nav_msgs::OccupancyGrid::ConstPtr& map)
{
  if (!map->header.frame_id.empty() && map->header.frame_id != params_.global_frame)
  {
    ROS_WARN_THROTTLE_NAMED(kWarningPeriod, kLogName,
                            "%s: inflated map in frame '%s', not '%s': ignored", nodeName(),
                            map->header.frame_id.c_str(), params_.global_frame.c_str());
    return;
  }
  try
  {
    inflated_map_ = fromMsg(*map);
    inflated_map_stamp_ = map->header.stamp;
  }
  catch (const std::invalid_argument& error)
  {
    ROS_WARN_NAMED(kLogName, "%s: inflated map ignored: %s", nodeName(), error.what());
    return;
  }
  checkMapUpdate();
}

void MoveBaseNode::onTrajectoryPath(const nav_msgs::Path& path)
{
  trajectory_path_.clear();
  trajectory_path_.reserve(path.poses.size());
  for (const auto& pose : path.poses)
    trajectory_path_.emplace_back(pose.pose.position.x, pose.pose.position.y);
  trajectory_path_received_ = ros::Time::now();
}

void MoveBaseNode::checkMapUpdate()
{
  // Only while driving a trajectory of this goal that the controller has taken up (its ~path
  // is then the generator's for our plan), and not while a replan is on its way already, nor
  // while the robot stands for an obstacle: the detour and the recovery are in charge then
  // (their /obstacle_map comes back as an inflated map too).
  if (phase_ != Phase::kDriving || point_goal_ || replan_pending_ || job_ || !inflated_map_ ||
      obstacle_state_ == "stopped" || obstacle_state_ == "blocked" || !state_ ||
      state_->trajectory_stamp.isZero() || state_->trajectory_stamp < plan_stamp_ ||
      trajectory_path_received_ < plan_stamp_)
    return;
  // From the reference robot while tracking (where a new plan is handed over), else the robot.
  Eigen::Vector2d from(state_->reference_x, state_->reference_y);
  geometry_msgs::PoseStamped robot;
  if (state_->phase != "tracking")
  {
    if (!robotPose(params_.global_frame, robot))
      return;
    from = Eigen::Vector2d(robot.pose.position.x, robot.pose.position.y);
  }
  const PathBlockage blockage = findPathBlockage(trajectory_path_, from, *inflated_map_);
  if (!blockage.blocked)
    return;
  ROS_INFO_NAMED(kLogName, "%s: the new map blocks the trajectory at (%.2f, %.2f): replanning",
                 nodeName(), blockage.point.x(), blockage.point.y());
  map_update_stamp_ = inflated_map_stamp_;
  startPlanning(counter_ ? counter_->passed() : 0,
                "replan on a map update (blocked at " +
                    formatXY(blockage.point.x(), blockage.point.y()) + ")");
}

// --- the periodic part ------------------------------------------------------------------------

void MoveBaseNode::onTimer(const ros::TimerEvent& /*event*/)
{
  const ros::Time now = ros::Time::now();
  if (planning_deferred_ && planning_threads_->load() == 0)
  {
    if (phase_ == Phase::kPlanning && job_)
      launchPlanning(deferred_first_);
    else
      planning_deferred_ = false;  // the goal ended meanwhile
  }
  if (phase_ == Phase::kPlanning && job_)
  {
    if (job_->done)
    {
      const std::shared_ptr<PlanJob> job = job_;  // onPlanDone drops job_
      onPlanDone(*job);
    }
    else if ((now - job_started_).toSec() > params_.plan_timeout)
      abort("no plan: the planner did not answer within plan_timeout = " +
            seconds(params_.plan_timeout));
  }
  else if (phase_ == Phase::kDriving)
  {
    if (replan_pending_ && (obstacle_map_count_ != replan_map_count_ ||
                            (now - replan_requested_).toSec() > kObstacleMapWait))
    {
      replan_pending_ = false;
      startPlanning(counter_ ? counter_->passed() : 0, replan_context_);
      replan_is_detour_ = replan_next_is_detour_;
    }
    else
      checkDriving();
  }
  else if (phase_ == Phase::kBraking && (now - brake_started_).toSec() > params_.brake_timeout)
  {
    awaiting_idle_ = false;
    finishPreempted("cancelled; the controller did not report rest within brake_timeout = " +
                    seconds(params_.brake_timeout));
  }
  if (phase_ != Phase::kIdle)
  {
    publishFeedback();
    publishProgress(phase_ == Phase::kPlanning  ? "planning"
                    : phase_ == Phase::kDriving ? "driving"
                                                : "braking",
                    "");
  }
}

bool MoveBaseNode::robotPose(const std::string& frame, geometry_msgs::PoseStamped& pose) const
{
  try
  {
    const geometry_msgs::TransformStamped transform = tf_buffer_.lookupTransform(
        frame.empty() ? params_.global_frame : frame, params_.robot_frame, ros::Time(0));
    pose.header = transform.header;
    pose.pose.position.x = transform.transform.translation.x;
    pose.pose.position.y = transform.transform.translation.y;
    pose.pose.position.z = transform.transform.translation.z;
    pose.pose.orientation = transform.transform.rotation;
    return true;
  }
  catch (const tf2::TransformException& error)
  {
    ROS_WARN_THROTTLE_NAMED(kWarningPeriod, kLogName, "%s: no pose of %s in '%s': %s", nodeName(),
                            params_.robot_frame.c_str(), frame.c_str(), error.what());
    return false;
  }
}

void MoveBaseNode::publishFeedback()
{
  if (!counter_ || goals_.empty())
    return;
  const std::size_t current = counter_->current();
  // base_position in the frame of the goal driven to, as move_base gives it.
  geometry_msgs::PoseStamped robot;
  if (!robotPose(goals_[current].header.frame_id, robot))
    return;
  const bool has_progress = state_ && state_->trajectory_stamp >= plan_stamp_ &&
                            !state_->trajectory_stamp.isZero() && phase_ == Phase::kDriving;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (kind_ == Kind::kMoveBase && move_base_server_.isActive())
  {
    move_base_msgs::MoveBaseFeedback feedback;
    feedback.base_position = robot;
    move_base_server_.publishFeedback(feedback);
  }
  if (kind_ == Kind::kWaypoints && waypoint_server_.isActive())
  {
    FollowWaypointsFeedback feedback;
    feedback.base_position = robot;
    feedback.current_waypoint = static_cast<std::uint32_t>(current);
    feedback.waypoints_reached = static_cast<std::uint32_t>(counter_->passed());
    feedback.distance_remaining = has_progress ? state_->distance_remaining : nan;
    feedback.time_remaining = has_progress ? state_->time_remaining : nan;
    waypoint_server_.publishFeedback(feedback);
  }
}

void MoveBaseNode::publishProgress(const std::string& status, const std::string& text)
{
  NavigationProgress progress;
  progress.header.stamp = ros::Time::now();
  progress.header.frame_id = params_.global_frame;
  progress.status = status;
  progress.text = text;
  progress.waypoint_count = static_cast<std::uint32_t>(goals_.size());
  if (counter_)
  {
    progress.current_waypoint = static_cast<std::uint32_t>(counter_->current());
    progress.waypoints_reached = static_cast<std::uint32_t>(counter_->passed());
  }
  const bool has_progress = state_ && state_->trajectory_stamp >= plan_stamp_ &&
                            !state_->trajectory_stamp.isZero() && status == "driving";
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (status == "succeeded")
    progress.distance_remaining = progress.time_remaining = 0.0;
  else
  {
    progress.distance_remaining = has_progress ? state_->distance_remaining : nan;
    progress.time_remaining = has_progress ? state_->time_remaining : nan;
  }
  if (std::isfinite(progress.time_remaining))
    progress.eta = progress.header.stamp + ros::Duration(progress.time_remaining);
  progress_publisher_.publish(progress);
}

void MoveBaseNode::publishCurrentGoal()
{
  if (!counter_ || goals_global_.empty())
    return;
  geometry_msgs::PoseStamped goal = goals_global_[counter_->current()];
  goal.header.stamp = ros::Time::now();
  current_goal_publisher_.publish(goal);
}

}  // namespace diff_drive_nav
