#include "diff_drive_nav/core/node_health.h"

#include <string>

namespace diff_drive_nav
{
HealthReport assessController(const ControllerHealth& health)
{
  HealthReport report;
  const HealthLevel stale_level = health.task ? HealthLevel::kError : HealthLevel::kWarn;
  const std::string held = health.task ? ": robot held" : ": a task would be held";
  if (!health.has_pose)
    addReason(
        report, stale_level,
        "no pose" + (health.pose_problem.empty() ? "" : " (" + health.pose_problem + ")") + held);
  else if (health.pose_age > health.pose_timeout)
    addReason(report, stale_level,
              formatReason("pose %.2f s old (> pose_timeout %.2f s)", health.pose_age,
                           health.pose_timeout) +
                  held);
  else if (health.pose_age > kPoseAgeWarningShare * health.pose_timeout)
    addReason(report, HealthLevel::kWarn,
              formatReason("pose %.2f s old, near pose_timeout %.2f s", health.pose_age,
                           health.pose_timeout));
  if (health.task && health.obstacle == "stopped")
    addReason(report, HealthLevel::kWarn, "stopped for an obstacle");
  else if (health.task && health.obstacle == "blocked")
    addReason(report, HealthLevel::kWarn, "blocked by an obstacle: detour requested");
  std::string task = health.task ? health.phase : (health.phase == "reached" ? "reached" : "idle");
  if (health.task && !health.goal.empty())
    task += " to " + health.goal;
  if (health.task && health.obstacle == "slowing")
    task += ", slowing for an obstacle";
  if (report.level == HealthLevel::kOk)
    report.message = task;
  else
    report.message += " (" + task + ")";
  return report;
}

HealthReport assessPlanner(const PlannerHealth& health)
{
  HealthReport report;
  if (!health.has_map)
  {
    addReason(report, HealthLevel::kError,
              health.map_refused.empty() ? "no map received yet on " + health.map_topic
                                         : "no map yet: the map on " + health.map_topic +
                                               " was refused: " + health.map_refused);
    return report;
  }
  if (!health.map_refused.empty())
    addReason(
        report, HealthLevel::kWarn,
        "last map on " + health.map_topic + " refused, previous one kept: " + health.map_refused);
  if (health.has_query && !health.query_ok)
    addReason(report, HealthLevel::kWarn,
              "last query failed " + formatReason("%.0f s ago", health.query_age) + ": " +
                  health.query_failure);
  if (report.level != HealthLevel::kOk)
    return report;
  if (!health.has_query)
    return {HealthLevel::kOk, "ready, no query yet"};
  return {HealthLevel::kOk, formatReason("ready, last plan %.2f m, %.0f s ago", health.query_length,
                                         health.query_age)};
}

}  // namespace diff_drive_nav
