// The controller's and the planner's /diagnostics verdicts (core/node_health.h).
#include <gtest/gtest.h>

#include "diff_drive_nav/core/node_health.h"
#include "expect_health.h"

namespace diff_drive_nav
{
namespace
{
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
  EXPECT_TRUE(reportIs(assessController(h), HealthLevel::kOk, "tracking to (8.50, 6.50, 1.57)"));
  h.obstacle = "slowing";
  EXPECT_TRUE(reportSays(assessController(h), HealthLevel::kOk, "slowing for an obstacle"));
  h.task = false;
  h.phase = "reached";
  EXPECT_EQ(assessController(h).message, "reached");
  h.phase = "idle";
  EXPECT_EQ(assessController(h).message, "idle");
  h = tracking();
  h.phase = "braking";
  EXPECT_TRUE(reportSays(assessController(h), HealthLevel::kOk, "braking"));
}

TEST(ControllerHealth, StalePoseHoldingATaskIsAnError)
{
  ControllerHealth h = tracking();
  h.pose_age = 0.8;
  EXPECT_TRUE(reportSays(assessController(h), HealthLevel::kError,
                         "pose 0.80 s old (> pose_timeout 0.50 s): robot held"));
  h.has_pose = false;
  h.pose_problem = "frame map does not exist";
  EXPECT_TRUE(reportSays(assessController(h), HealthLevel::kError,
                         "no pose (frame map does not exist): robot held"));
  // Without a task nothing is held yet: a warning.
  h.task = false;
  EXPECT_TRUE(reportSays(assessController(h), HealthLevel::kWarn, "a task would be held"));
}

TEST(ControllerHealth, PoseNearTheTimeoutIsAWarning)
{
  ControllerHealth h = tracking();
  h.pose_age = 0.3;  // > half of pose_timeout
  EXPECT_TRUE(reportSays(assessController(h), HealthLevel::kWarn, "near pose_timeout"));
  h.pose_age = 0.2;
  EXPECT_EQ(assessController(h).level, HealthLevel::kOk);
}

TEST(ControllerHealth, StoppedOrBlockedForAnObstacleIsAWarning)
{
  ControllerHealth h = tracking();
  h.obstacle = "stopped";
  EXPECT_TRUE(reportSays(assessController(h), HealthLevel::kWarn, "stopped for an obstacle"));
  h.obstacle = "blocked";
  EXPECT_TRUE(reportSays(assessController(h), HealthLevel::kWarn, "blocked by an obstacle"));
  // Both reasons, the worst level.
  h.pose_age = 1.0;
  const HealthReport report = assessController(h);
  EXPECT_TRUE(reportSays(report, HealthLevel::kError, "robot held"));
  EXPECT_TRUE(reportSays(report, HealthLevel::kError, "blocked by an obstacle"));
}

TEST(PlannerHealth, NoMapIsAnError)
{
  PlannerHealth h;
  EXPECT_TRUE(reportIs(assessPlanner(h), HealthLevel::kError, "no map received yet on map"));
  h.map_refused = "resolution must be > 0";
  EXPECT_TRUE(reportSays(assessPlanner(h), HealthLevel::kError, "refused: resolution must be > 0"));
}

TEST(PlannerHealth, RefusedMapAndFailedQueryAreWarningsWithTheReason)
{
  PlannerHealth h;
  h.has_map = true;
  EXPECT_TRUE(reportIs(assessPlanner(h), HealthLevel::kOk, "ready, no query yet"));
  h.has_query = true;
  h.query_ok = true;
  h.query_length = 12.345;
  h.query_age = 3.0;
  EXPECT_TRUE(reportIs(assessPlanner(h), HealthLevel::kOk, "ready, last plan 12.35 m, 3 s ago"));
  h.query_ok = false;
  h.query_failure = "the goal is inside an obstacle";
  EXPECT_TRUE(reportSays(assessPlanner(h), HealthLevel::kWarn,
                         "last query failed 3 s ago: the goal is inside an obstacle"));
  h.query_ok = true;
  h.map_refused = "width must be > 0";
  EXPECT_TRUE(
      reportSays(assessPlanner(h), HealthLevel::kWarn, "previous one kept: width must be > 0"));
}

}  // namespace
}  // namespace diff_drive_nav
