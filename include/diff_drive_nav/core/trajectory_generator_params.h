/// \file
/// The trajectory_generator node's parameters (config/trajectory_generator.yaml) and their
/// rules, ROS-free so they are unit-tested without a roscore.
#pragma once

#include <string>

#include "diff_drive_nav/core/corner_check.h"
#include "diff_drive_nav/core/time_allocation.h"

namespace diff_drive_nav
{
/// Everything the node reads (config/trajectory_generator.yaml; the speed limits come from
/// config/robot.yaml)).
struct TrajectoryGeneratorParams
{
  TrajectoryLimits limits;  ///< max_linear_speed, max_angular_speed, ~max_acceleration
  /// ~max_corner_rounds, ~min_split_length; clearance = robot_radius (robot.yaml) +
  /// corner_clearance_margin
  CornerCheckParams corner_check;
  /// ~corner_clearance_margin: the trajectory keeps robot_radius + this from the walls wherever
  /// its plan's edges do [m], >= 0. Below prm_planner's safety_margin (0.03), which the plan's
  /// corner nodes keep exactly: the spline smoothing such a node dips a little nearer.
  double corner_clearance_margin = 0.02;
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
  /// ~robot_frame: the robot's frame (tf from map_frame): a plan from rest must start where it
  /// stands.
  std::string robot_frame = "base_link";
  /// ~inflated_map_topic: the planner's map with obstacles grown by robot_radius.
  std::string inflated_map_topic = "/prm_planner/inflated_map";

  /// Throws std::invalid_argument naming the first parameter that breaks its rule.
  void validate() const;
};

}  // namespace diff_drive_nav
