/// \file
/// The controller's and the planner's health for /diagnostics: what the node knows, and the
/// verdict OK / WARN / ERROR with the reason (ROS-free, unit-tested).
#pragma once

#include <string>

#include "diff_drive_nav/core/driver_health.h"

namespace diff_drive_nav
{
/// What the controller knows at a diagnostics update.
struct ControllerHealth
{
  bool has_pose = false;           ///< tf gives map -> base_link at all
  double pose_age = 0.0;           ///< Of that pose [s]
  double pose_timeout = 0.5;       ///< The node's pose_timeout [s]
  bool task = false;               ///< A task runs (the robot is held when the pose is stale)
  std::string phase = "idle";      ///< Last phase on ~state ("idle", "tracking", "braking"...)
  std::string goal;                ///< The task's goal, as text ("" when none)
  std::string obstacle = "clear";  ///< The obstacle guard: clear, slowing, stopped, blocked
  std::string pose_problem;        ///< Why tf gave no pose (when !has_pose)
};

/// A pose older than this share of pose_timeout: WARN (it is about to hold the robot).
constexpr double kPoseAgeWarningShare = 0.5;

/// The verdict. ERROR: no pose, or one older than pose_timeout, while a task runs (the robot
/// is held). WARN: the same without a task (a task would be held), a pose near pose_timeout,
/// stopped or blocked for an obstacle. OK: the task ("idle", "tracking to ...", "reached",
/// "braking"), with "slowing for an obstacle" when the guard slows it.
HealthReport assessController(const ControllerHealth& health);

/// What the planner knows at a diagnostics update.
struct PlannerHealth
{
  bool has_map = false;  ///< A roadmap has been built on a map
  std::string map_topic = "map";
  std::string map_refused;    ///< Why the last map was refused ("" when it was accepted)
  bool has_query = false;     ///< A plan was asked for
  bool query_ok = false;      ///< ... and found
  std::string query_failure;  ///< Its reason when not
  double query_length = 0.0;  ///< Of the last plan found [m]
  double query_age = 0.0;     ///< Since the last query [s]
};

/// The verdict. ERROR: no map yet ("no map received yet", or the reason the map was refused).
/// WARN: the last map refused (the previous one kept), the last query failed (its reason).
/// OK: "ready" with the last plan's length.
HealthReport assessPlanner(const PlannerHealth& health);

}  // namespace diff_drive_nav
