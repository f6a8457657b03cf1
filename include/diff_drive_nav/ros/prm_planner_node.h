/// \file
/// The prm_planner node: inflates each /map, builds the roadmap once per map, and answers
/// /move_base_simple/goal (start: the robot's pose from tf) with a latched /plan and ~make_plan
/// (nav_msgs/GetPlan, start from the request) with the plan in the response.
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <dynamic_reconfigure/server.h>
#include <geometry_msgs/PoseStamped.h>
#include <nav_msgs/GetPlan.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "diff_drive_nav/PlanPath.h"

#include "diff_drive_nav/ControllerState.h"
#include "diff_drive_nav/PlannerConfig.h"
#include "diff_drive_nav/planning/prm_planner.h"
#include "diff_drive_nav/ros/parameters.h"

namespace diff_drive_nav
{
class PrmPlannerNode
{
public:
  /// Reads and validates the parameters (robot_radius from config/robot.yaml) and wires topics.
  /// \throws std::invalid_argument naming the parameter that breaks its rule
  PrmPlannerNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh);

private:
  /// Reads, validates and logs the node's, the roadmap's and the inflation's parameters.
  /// \throws std::invalid_argument naming the parameter that breaks its rule
  void readParams(ParameterReader reader);
  void onMap(const nav_msgs::OccupancyGrid::ConstPtr& map);
  void onGoal(const geometry_msgs::PoseStamped::ConstPtr& goal);
  /// /obstacle_map (the controller's local layer: /map plus an obstacle that blocks the path):
  /// rebuilds on it as on a new /map, then replans the last goal from the robot's pose.
  void onObstacleMap(const nav_msgs::OccupancyGrid::ConstPtr& map);
  bool onMakePlan(nav_msgs::GetPlan::Request& request, nav_msgs::GetPlan::Response& response);
  /// ~plan_path (diff_drive_nav/PlanPath): as ~make_plan, with the reason of a
  /// failure and the stamp of the map planned on.
  bool onPlanPath(PlanPath::Request& request, PlanPath::Response& response);

  /// Plans between two poses given in any frame tf knows; logs the outcome and updates
  /// ~roadmap. An empty path on failure, its reason in *reason when given.
  nav_msgs::Path planPath(const geometry_msgs::PoseStamped& start,
                          const geometry_msgs::PoseStamped& goal, double goal_tolerance = 0.0,
                          std::string* reason = nullptr);
  /// The pose in global_frame; false (with the reason logged, and in *reason) when tf cannot
  /// give it.
  bool toGlobalFrame(const geometry_msgs::PoseStamped& pose, Pose2D& result,
                     std::string* reason = nullptr) const;
  nav_msgs::Path toPathMsg(const PlanResult& result) const;
  void publishRoadmap(const PlanResult* result);

  PrmPlannerNodeParams params_;
  PrmParams prm_params_;
  InflationParams inflation_params_;
  std::unique_ptr<PrmPlanner> planner_;  ///< Null until the first /map
  /// What planner_ was built with: another safety_margin (reconfigure) builds anew, the same
  /// follows each new map (PrmPlanner::updateMap).
  InflationParams planner_inflation_;

  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  ros::Publisher plan_publisher_;
  ros::Publisher roadmap_publisher_;
  ros::Publisher inflated_map_publisher_;
  ros::Subscriber map_subscriber_;
  ros::Subscriber goal_subscriber_;
  ros::Subscriber obstacle_map_subscriber_;
  geometry_msgs::PoseStamped::ConstPtr last_goal_;  ///< Of /move_base_simple/goal, for detours
  /// The controller's latest ~state: while it tracks a trajectory, a goal is planned from the
  /// reference robot's pose (where trajectory_generator hands the new plan over), not from
  /// the robot's.
  ControllerState controller_state_;
  ros::Subscriber controller_state_subscriber_;
  ros::ServiceServer make_plan_service_;
  ros::ServiceServer plan_path_service_;
  ros::Time map_stamp_;                         ///< Of the map the roadmap was built on
  std::vector<std::int8_t> obstacle_map_data_;  ///< The last /obstacle_map's cells

  // Live tuning of safety_margin (dynamic_reconfigure, cfg/Planner.cfg).
  void onReconfigure(PlannerConfig& config, uint32_t level);
  nav_msgs::OccupancyGrid::ConstPtr last_map_;  ///< The map the roadmap was built on
  boost::recursive_mutex reconfigure_mutex_;
  std::unique_ptr<dynamic_reconfigure::Server<PlannerConfig>> reconfigure_;

  // /diagnostics: roadmap size, map, last query (core/node_health.h).
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& status);
  /// Remembers the outcome of a query for /diagnostics.
  void recordQuery(const nav_msgs::Path& path, const std::string& reason);
  diagnostic_updater::Updater diagnostics_;
  ros::Timer diagnostics_timer_;
  std::string map_refused_;  ///< Why the last map was refused ("" when accepted)
  bool has_query_ = false, query_ok_ = false;
  std::string query_failure_;
  double query_length_ = 0.0;  ///< [m]
  ros::Time query_time_;

  // Unknown terrain: with allow_unknown, a start or goal beyond the map (the growing
  // map of mapping mode) grows the planner's grid with unknown cells to contain it.
  /// Rebuilds on last_map_ grown to contain the points when they are not inside it yet.
  void extendForQuery(const Pose2D& start, const Pose2D& goal);
  std::vector<Eigen::Vector2d>
      extent_points_;  ///< Starts and goals the grid is grown to contain [m]
};

}  // namespace diff_drive_nav
