// The controller's and the planner's /diagnostics verdicts (core/node_health.h).
#include <gtest/gtest.h>

#include <string>

#include "diff_drive_nav/core/node_health.h"

namespace diff_drive_nav
{
namespace
{
bool contains(const std::string& text, const std::string& part)
{
  return text.find(part) != std::string::npos;
}

ControllerHealth tracking()
{
  ControllerHealth h;
  h.has_pose = true;
  h.pose_age = 0.05;
  h.pose_timeout = 0.5;
  h.task = true;
  h.phase = "tracking";
  h.goal = "(8.50, 6.50, 1.57)";
  return h;
}

TEST(ControllerHealth, TaskStatesAreOkWithTheGoal)
{
  ControllerHealth h = tracking();
  HealthReport report = assessController(h);
  EXPECT_EQ(report.level, HealthLevel::kOk);
  EXPECT_EQ(report.message, "tracking to (8.50, 6.50, 1.57)");
  h.obstacle = "slowing";
  report = assessController(h);
  EXPECT_EQ(report.level, HealthLevel::kOk);
  EXPECT_TRUE(contains(report.message, "slowing for an obstacle")) << report.message;
  h.task = false;
  h.phase = "reached";
  EXPECT_EQ(assessController(h).message, "reached");
  h.phase = "idle";
  EXPECT_EQ(assessController(h).message, "idle");
  h = tracking();
  h.phase = "braking";
  EXPECT_EQ(assessController(h).level, HealthLevel::kOk);
  EXPECT_TRUE(contains(assessController(h).message, "braking"));
}

TEST(ControllerHealth, StalePoseHoldingATaskIsAnError)
{
  ControllerHealth h = tracking();
  h.pose_age = 0.8;
  HealthReport report = assessController(h);
  EXPECT_EQ(report.level, HealthLevel::kError);
  EXPECT_TRUE(contains(report.message, "pose 0.80 s old (> pose_timeout 0.50 s): robot held"))
      << report.message;
  h.has_pose = false;
  h.pose_problem = "frame map does not exist";
  report = assessController(h);
  EXPECT_EQ(report.level, HealthLevel::kError);
  EXPECT_TRUE(contains(report.message, "no pose (frame map does not exist): robot held"))
      << report.message;
  // Without a task nothing is held yet: a warning.
  h.task = false;
  report = assessController(h);
  EXPECT_EQ(report.level, HealthLevel::kWarn);
  EXPECT_TRUE(contains(report.message, "a task would be held")) << report.message;
}

TEST(ControllerHealth, PoseNearTheTimeoutIsAWarning)
{
  ControllerHealth h = tracking();
  h.pose_age = 0.3;  // > half of pose_timeout
  HealthReport report = assessController(h);
  EXPECT_EQ(report.level, HealthLevel::kWarn);
  EXPECT_TRUE(contains(report.message, "near pose_timeout")) << report.message;
  h.pose_age = 0.2;
  EXPECT_EQ(assessController(h).level, HealthLevel::kOk);
}

TEST(ControllerHealth, StoppedOrBlockedForAnObstacleIsAWarning)
{
  ControllerHealth h = tracking();
  h.obstacle = "stopped";
  HealthReport report = assessController(h);
  EXPECT_EQ(report.level, HealthLevel::kWarn);
  EXPECT_TRUE(contains(report.message, "stopped for an obstacle")) << report.message;
  h.obstacle = "blocked";
  report = assessController(h);
  EXPECT_EQ(report.level, HealthLevel::kWarn);
  EXPECT_TRUE(contains(report.message, "blocked by an obstacle")) << report.message;
  // Both reasons, the worst level.
  h.pose_age = 1.0;
  report = assessController(h);
  EXPECT_EQ(report.level, HealthLevel::kError);
  EXPECT_TRUE(contains(report.message, "robot held")) << report.message;
  EXPECT_TRUE(contains(report.message, "blocked by an obstacle")) << report.message;
}

TEST(PlannerHealth, NoMapIsAnError)
{
  PlannerHealth h;
  HealthReport report = assessPlanner(h);
  EXPECT_EQ(report.level, HealthLevel::kError);
  EXPECT_EQ(report.message, "no map received yet on map");
  h.map_refused = "resolution must be > 0";
  report = assessPlanner(h);
  EXPECT_EQ(report.level, HealthLevel::kError);
  EXPECT_TRUE(contains(report.message, "refused: resolution must be > 0")) << report.message;
}

TEST(PlannerHealth, RefusedMapAndFailedQueryAreWarningsWithTheReason)
{
  PlannerHealth h;
  h.has_map = true;
  EXPECT_EQ(assessPlanner(h).level, HealthLevel::kOk);
  EXPECT_EQ(assessPlanner(h).message, "ready, no query yet");
  h.has_query = true;
  h.query_ok = true;
  h.query_length = 12.345;
  h.query_age = 3.0;
  EXPECT_EQ(assessPlanner(h).level, HealthLevel::kOk);
  EXPECT_EQ(assessPlanner(h).message, "ready, last plan 12.35 m, 3 s ago");
  h.query_ok = false;
  h.query_failure = "the goal is inside an obstacle";
  HealthReport report = assessPlanner(h);
  EXPECT_EQ(report.level, HealthLevel::kWarn);
  EXPECT_TRUE(contains(report.message, "last query failed 3 s ago: the goal is inside an obstacle"))
      << report.message;
  h.query_ok = true;
  h.map_refused = "width must be > 0";
  report = assessPlanner(h);
  EXPECT_EQ(report.level, HealthLevel::kWarn);
  EXPECT_TRUE(contains(report.message, "previous one kept: width must be > 0")) << report.message;
}

}  // namespace
}  // namespace diff_drive_nav
