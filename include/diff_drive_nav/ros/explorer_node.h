/// \file
/// The explorer node (`sim.launch explore:=true` with `localization:=mapping`): drives
/// to the nearest reachable frontier of the growing /map through the move_base action, again
/// and again; a frontier goal that fails (or takes longer than ~goal_timeout) is blacklisted,
/// one reached too (so nothing is tried forever). When no frontier is left it drives back to
/// where it started and saves the map through the localizer's ~save_map. The frontier logic is
/// ROS-free (core/exploration.h); this class reads parameters and wires topics.
///
/// Topics: subscribes `map`; publishes `~frontiers` (visualization_msgs/MarkerArray: frontier
/// cells, the target, the blacklist) and `~state` (std_msgs/String, latched: waiting,
/// exploring, returning, saving, done: <summary>, failed: <reason>). Uses the `move_base`
/// action and `~save_map_service`.
#pragma once

#include <actionlib/client/simple_action_client.h>
#include <move_base_msgs/MoveBaseAction.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/ros.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "diff_drive_nav/core/exploration.h"
#include "diff_drive_nav/core/types.h"
#include "diff_drive_nav/ros/parameters.h"

namespace diff_drive_nav
{
/// Reads the explorer's parameters (private names; defaults = ExplorerParams).
/// \throws std::invalid_argument naming the parameter that breaks its rule
ExplorerParams loadExplorerParams(ParameterReader& reader);

class ExplorerNode
{
public:
  /// \throws std::invalid_argument on an invalid parameter
  ExplorerNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh);

private:
  using MoveBaseClient = actionlib::SimpleActionClient<move_base_msgs::MoveBaseAction>;
  enum class Stage
  {
    kWaiting,
    kExploring,
    kReturning,
    kSaving,
    kDone
  };

  void onMap(const nav_msgs::OccupancyGrid::ConstPtr& map);
  void onTimer(const ros::TimerEvent& event);
  void explore(const Pose2D& robot);
  void sendGoal(const Eigen::Vector2d& target, double yaw);
  void onGoalDone(unsigned goal_id, const actionlib::SimpleClientGoalState& state);
  void saveMap();
  bool robotPose(Pose2D& pose) const;
  void publishState(const std::string& state);
  void publishMarkers();

  ExplorerParams params_;
  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  MoveBaseClient client_;
  ros::Subscriber map_subscriber_;
  ros::Subscriber planner_map_subscriber_;  ///< The planner's inflated map: it has a map
  bool planner_has_map_ = false;
  ros::Publisher markers_publisher_, state_publisher_;
  ros::Timer timer_;

  std::optional<OccupancyGrid> map_;
  std::optional<OccupancyGrid> inflated_;  ///< map_ inflated by target_clearance
  /// map_ inflated by target_clearance with unknown cells as obstacles: where targets lie
  std::optional<OccupancyGrid> clear_;
  std::vector<Frontier> frontiers_;
  bool frontiers_stale_ = true;

  Stage stage_ = Stage::kWaiting;
  std::string state_text_;
  std::optional<Pose2D> start_;
  bool goal_active_ = false;
  unsigned goal_id_ = 0;
  Eigen::Vector2d target_ = Eigen::Vector2d::Zero();  ///< The goal's position [m]
  /// The frontier cell the goal approaches (what is blacklisted, what must stay open) [m]
  Eigen::Vector2d target_frontier_ = Eigen::Vector2d::Zero();
  ros::Time goal_sent_;
  std::vector<Eigen::Vector2d> blacklist_;
  unsigned reached_ = 0, closed_ = 0, failed_ = 0;
  std::string return_result_;
  ros::Time started_;
};

}  // namespace diff_drive_nav
