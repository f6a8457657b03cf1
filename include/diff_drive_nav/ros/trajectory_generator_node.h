/// \file
/// The trajectory_generator node (CONTRACT.md): /plan (nav_msgs/Path) and the planner's
/// inflated map in; /trajectory (the timed C2 spline, exact) and ~path (nav_msgs/Path sampled
/// for rviz) out. The maths is in core/time_allocation.h and core/corner_check.h; this class
/// reads parameters, converts the plan and publishes.
#pragma once

#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "diff_drive_nav/ControllerState.h"
#include "diff_drive_nav/core/corner_check.h"
#include "diff_drive_nav/core/occupancy_grid.h"
#include "diff_drive_nav/core/spline_trajectory.h"
#include "diff_drive_nav/core/time_allocation.h"

namespace diff_drive_nav
{
/// Everything the node reads (config/trajectory_generator.yaml; the speed limits come from
/// config/robot.yaml through loadRobotParams).
struct TrajectoryGeneratorParams
{
  TrajectoryLimits limits;           ///< max_linear_speed, max_angular_speed, ~max_acceleration
  CornerCheckParams corner_check;    ///< ~max_corner_rounds, ~min_split_length
  double path_sample_period = 0.05;  ///< ~path_sample_period: time between ~path poses [s], > 0
  /// ~knot_spacing: longest piece of a plan's edge between knots (densifyWaypoints) [m], > 0
  double knot_spacing = kDefaultKnotSpacing;
  /// ~corner_length: knot-free length next to a plan's corner (densifyWaypoints) [m], >= 0
  double corner_length = kDefaultCornerLength;
  /// ~handover_lead: a plan that comes while the robot tracks a trajectory starts from the
  /// reference's state this long after the plan arrives, on the trajectory in force [s], > 0
  double handover_lead = 0.1;
  double transform_timeout = 0.2;  ///< ~transform_timeout: wait for a plan's tf [s], >= 0
  /// ~max_plan_age: a plan whose stamp is further than this from now (or unset) is refused, so
  /// a latched /plan replayed to a restarted node never moves the robot again
  /// (core/message_age.h) [s], > 0
  double max_plan_age = 1.0;
  std::string map_frame = "map";  ///< ~map_frame: frame of /trajectory and the corner check
  /// ~inflated_map_topic: the planner's map with obstacles grown by robot_radius.
  std::string inflated_map_topic = "/prm_planner/inflated_map";

  /// Throws std::invalid_argument naming the first parameter that breaks its rule.
  void validate() const;
};

/// Reads and validates the node's parameters (private names; robot limits via loadRobotParams).
/// \throws std::invalid_argument naming the parameter that breaks its rule
TrajectoryGeneratorParams loadTrajectoryGeneratorParams(const ros::NodeHandle& nh,
                                                        const ros::NodeHandle& private_nh);

class TrajectoryGeneratorNode
{
public:
  /// \throws std::invalid_argument on an invalid parameter
  TrajectoryGeneratorNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh);

private:
  void onPlan(const nav_msgs::Path& plan);
  void onControllerState(const ControllerState& state);
  /// Where the reference of the trajectory in force will be at now + handover_lead, from the
  /// controller's clock on it; false when there is no moving reference to hand over from.
  bool handoverState(const ros::Time& now, ros::Time& time, TrajectoryPoint& point) const;
  void onInflatedMap(const nav_msgs::OccupancyGrid& map);

  /// The plan's positions in map_frame and the goal's yaw there.
  /// \throws std::invalid_argument when a pose is not finite or the plan's frame has no
  ///         transform to map_frame
  std::vector<Eigen::Vector2d> waypointsInMapFrame(const nav_msgs::Path& plan,
                                                   double& final_heading);
  /// The timed trajectory, corner-checked when the inflated map is known.
  /// \param clean  When given: set to false (and no warning logged) if the corner check left
  ///               the trajectory outside free space somewhere
  SplineTrajectory generate(const std::vector<Eigen::Vector2d>& waypoints, double final_heading,
                            const Eigen::Vector2d& start_velocity, bool* clean);
  /// Publishes /trajectory and ~path; ~path starts with the poses of the trajectory in force up
  /// to a hand-over's start_time (from `from`), so it shows where the robot will go.
  void publish(const SplineTrajectory& trajectory, const ros::Time& start_time,
               const ros::Time& from);

  TrajectoryGeneratorParams params_;
  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  std::optional<OccupancyGrid> inflated_map_;
  bool warned_without_map_ = false;
  SplineTrajectory last_trajectory_;  ///< The trajectory in force (empty: none)
  ros::Time last_start_;              ///< Its start_time
  /// When this node subscribed to /plan: an older plan is a replay (predatesError)
  ros::Time started_;
  /// Longest wait for a valid ROS time (the first /clock) at start-up [s]
  static constexpr double kClockWait = 10.0;
  std::optional<ControllerState> controller_state_;  ///< The latest ~state of the controller
  ros::Subscriber state_subscriber_;
  ros::Subscriber plan_subscriber_;
  ros::Subscriber map_subscriber_;
  ros::Publisher trajectory_publisher_;
  ros::Publisher path_publisher_;
};

}  // namespace diff_drive_nav
