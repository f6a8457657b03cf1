/// \file
/// The move_base server: a move_base-compatible navigation interface on top of
/// prm_planner, trajectory_generator and controller. Actions `move_base`
/// (move_base_msgs/MoveBaseAction) and `move_base/follow_waypoints` (FollowWaypointsAction),
/// `/move_base_simple/goal` as a goal of the same server, `move_base/current_goal`,
/// `move_base/progress`, `move_base/clear_costmaps`. One goal at a time: a new goal on either
/// action preempts the running one (SimpleActionServer semantics, as move_base).
///
/// A goal is validated (move_base's quaternion rules, a finite position, a known frame), planned
/// leg by leg on prm_planner's ~plan_path (which gives the reason of a failure), published as
/// one /plan for the trajectory generator, and followed on the controller's ~state until it
/// latches "reached". A cancel brakes the robot through the controller's ~brake. Obstacles: a
/// controller "blocked" report replans around the marked obstacle; stopped for obstacles
/// longer than ~max_blocked_time in all, the marks are cleared and the goal replanned once,
/// the next time the goal aborts.
#pragma once

#include <actionlib/server/simple_action_server.h>
#include <geometry_msgs/PoseStamped.h>
#include <move_base_msgs/MoveBaseAction.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <std_msgs/String.h>
#include <std_srvs/Empty.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <Eigen/Core>
#include <atomic>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "diff_drive_nav/ControllerState.h"
#include "diff_drive_nav/FollowWaypointsAction.h"
#include "diff_drive_nav/core/navigation_goal.h"
#include "diff_drive_nav/core/occupancy_grid.h"
#include "diff_drive_nav/ros/parameters.h"

namespace diff_drive_nav
{
/// Reads the server's parameters (private names; defaults = NavigationServerParams).
/// \throws std::invalid_argument naming the parameter that breaks its rule
NavigationServerParams loadNavigationServerParams(ParameterReader& reader);

class MoveBaseNode
{
public:
  /// \throws std::invalid_argument on an invalid parameter
  MoveBaseNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh);
  ~MoveBaseNode();

private:
  MoveBaseNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh, ParameterReader reader);
  using MoveBaseServer = actionlib::SimpleActionServer<move_base_msgs::MoveBaseAction>;
  using WaypointServer = actionlib::SimpleActionServer<FollowWaypointsAction>;
  enum class Kind
  {
    kNone,
    kMoveBase,
    kWaypoints
  };
  enum class Phase
  {
    kIdle,      ///< No goal
    kPlanning,  ///< Waiting for the planner (the robot may still follow an older trajectory)
    kDriving,   ///< /plan published; following the controller's ~state
    kBraking    ///< Cancelled: braking to rest, then PREEMPTED
  };
  /// What a planning thread hands back.
  struct PlanJob
  {
    std::atomic<bool> done{false};
    bool success = false;
    nav_msgs::Path path;
    std::string reason;
    int failed_waypoint = -1;
  };

  void onMoveBaseGoal();
  void onMoveBasePreempt();
  void onWaypointsGoal();
  void onWaypointsPreempt();
  void onSimpleGoal(const geometry_msgs::PoseStamped& goal);
  void onState(const ControllerState& state);
  void onObstacleState(const std_msgs::String& state);
  void onObstacleMap(const nav_msgs::OccupancyGrid::ConstPtr& map);
  bool onClearCostmaps(std_srvs::Empty::Request& request, std_srvs::Empty::Response& response);
  void onTimer(const ros::TimerEvent& event);

  /// Validates and transforms the goals, then plans; aborts at once with the reason otherwise.
  void startTask(Kind kind, const std::vector<geometry_msgs::PoseStamped>& goals);
  /// Plans from the robot through goals first..last in a thread of its own.
  void startPlanning(std::size_t first, const std::string& context);
  /// Starts the thread of job_ (planning goals first.. of goals_global_) when no planning
  /// thread runs; otherwise it is deferred to onTimer (one thread at a time).
  void launchPlanning(std::size_t first);
  static void planLegs(std::shared_ptr<PlanJob> job, std::string service,
                       geometry_msgs::PoseStamped start,
                       std::vector<geometry_msgs::PoseStamped> goals, std::size_t first,
                       ros::Time required_map_stamp, double timeout,
                       std::shared_ptr<std::atomic<int>> threads);
  /// Counts a goal from topic; past kMaxGoalRate goals in a second of wall time it warns
  /// (throttled) and returns false, so the caller logs no line per goal.
  bool noteGoal(const std::string& topic, ros::WallTime& window_start, int& count);
  void onPlanDone(const PlanJob& job);
  void checkDriving();
  void checkObstacles(const ros::Time& now);
  /// Replans from the robot through the waypoints not passed yet, once the controller's newest
  /// /obstacle_map has arrived (or after kObstacleMapWait).
  void requestReplan(const std::string& context, bool detour);
  void succeed();
  /// Ends the goal ABORTED with text (waypoint index for follow_waypoints) and stops the robot.
  void abort(const std::string& text, int failed_waypoint = -1);
  /// Ends the goal PREEMPTED with text.
  void finishPreempted(const std::string& text);
  void cancel();
  /// Asks the controller to brake to rest; /plan is emptied once it reports idle.
  void stopRobot();
  /// Publishes an empty /plan (nothing left to drive; no longer waiting for idle) and ends a
  /// braking goal PREEMPTED with braking_text.
  void emptyPlan(const std::string& braking_text);
  bool clearObstacles();
  void publishPlan(const nav_msgs::Path& path);
  void publishFeedback();
  void publishProgress(const std::string& status, const std::string& text);
  void publishCurrentGoal();
  /// The robot's pose in frame (tf), if there is one.
  bool robotPose(const std::string& frame, geometry_msgs::PoseStamped& pose) const;
  std::string describeGoal(std::size_t index) const;

  NavigationServerParams params_;
  std::string planner_service_, brake_service_, clear_service_;
  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;

  MoveBaseServer move_base_server_;
  WaypointServer waypoint_server_;
  ros::Publisher action_goal_publisher_, plan_publisher_, current_goal_publisher_;
  ros::Publisher progress_publisher_, controller_goal_publisher_;
  ros::Subscriber simple_goal_subscriber_, state_subscriber_, obstacle_state_subscriber_;
  ros::Subscriber obstacle_map_subscriber_;
  ros::ServiceServer clear_costmaps_service_;
  ros::Timer timer_;
  unsigned simple_goal_count_ = 0;
  // Goal floods: goals per second on each input, and the planning threads still
  // running (a new goal drops the job of the last one, not its thread): at most one runs, a
  // later goal's planning waits for it (planning_deferred_), so a flood starts no more.
  static constexpr int kMaxGoalRate = 50;  ///< [goals/s] beyond it a flood is warned of
  ros::WallTime simple_goal_window_, action_goal_window_;
  int simple_goals_in_window_ = 0, action_goals_in_window_ = 0;
  std::shared_ptr<std::atomic<int>> planning_threads_ = std::make_shared<std::atomic<int>>(0);
  bool planning_deferred_ = false;
  /// Replans of the goal after the controller stopped its task, at most kMax...
  int controller_replans_ = 0;
  static constexpr int kMaxControllerReplans = 3;
  std::size_t deferred_first_ = 0;

  // The running goal.
  Kind kind_ = Kind::kNone;
  Phase phase_ = Phase::kIdle;
  std::vector<geometry_msgs::PoseStamped> goals_;         ///< As given (feedback frames)
  std::vector<geometry_msgs::PoseStamped> goals_global_;  ///< In global_frame, normalised
  std::optional<WaypointCounter> counter_;
  std::optional<BlockageBudget> budget_;
  std::shared_ptr<PlanJob> job_;
  ros::Time job_started_;
  std::string plan_context_;  ///< What the running plan is for, in a failure's text
  ros::Time plan_stamp_;      ///< header.stamp of the /plan of the goal
  /// That /plan replans one the controller had not taken up: it gets no second replan
  bool replanned_untaken_ = false;
  bool replanning_untaken_ = false;  ///< The replan of such a plan is under way
  bool point_goal_ = false;          ///< The goal went to controller/goal (the robot stands on it)
  ros::Time no_pose_since_;          ///< Zero: the controller has a pose
  ros::Time brake_started_;

  // The controller.
  std::optional<ControllerState> state_;
  SilenceWatch state_silence_;  ///< The controller's ~state, on both clocks
  bool awaiting_idle_ = false;  ///< A brake was asked: the next idle empties /plan
  std::string obstacle_state_ = "clear";
  bool replan_pending_ = false;  ///< A detour or recovery waits for the new /obstacle_map
  bool replan_next_is_detour_ = false;
  bool replan_is_detour_ = false;  ///< The running plan is a detour (its failure: recovery)
  std::string replan_context_;
  unsigned replan_map_count_ = 0;
  ros::Time replan_requested_;
  unsigned obstacle_map_count_ = 0;
  ros::Time obstacle_map_stamp_;

  // Replanning on map updates: the planner's inflated map and the trajectory the
  // generator laid (its ~path), checked against each other on every new map.
  void onInflatedMap(const nav_msgs::OccupancyGrid::ConstPtr& map);
  void onTrajectoryPath(const nav_msgs::Path& path);
  /// Replans the goal when the newest inflated map blocks the rest of the trajectory.
  void checkMapUpdate();
  ros::Subscriber inflated_map_subscriber_, trajectory_path_subscriber_;
  std::optional<OccupancyGrid> inflated_map_;
  ros::Time inflated_map_stamp_;  ///< The map it was made of (the planner's map_stamp)
  std::vector<Eigen::Vector2d> trajectory_path_;  ///< The generator's latest ~path [m]
  ros::Time trajectory_path_received_;
  ros::Time map_update_stamp_;  ///< A replan for a map update must be planned on this map
};

}  // namespace diff_drive_nav
