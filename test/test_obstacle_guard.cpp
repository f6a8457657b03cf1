#include <gtest/gtest.h>

#include "expect_rejected.h"

#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include "diff_drive_nav/core/diff_drive_simulation.h"
#include "diff_drive_nav/core/kinematics.h"
#include "diff_drive_nav/core/laser_scanner.h"
#include "diff_drive_nav/core/obstacle_guard.h"
#include "obstacle_loop.h"
#include "reference_curves.h"

namespace diff_drive_nav
{
namespace
{
constexpr double kExact = 1e-9;
constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr double kSampleTime = 0.02;

TEST(StoppingDistance, LatencyPlusBrakingAndItsInverse)
{
  EXPECT_NEAR(stoppingDistance(0.5, 0.5, 0.2), 0.5 * 0.2 + 0.25 / 1.0, kExact);
  EXPECT_NEAR(stoppingDistance(0.0, 0.5, 0.2), 0.0, kExact);
  for (double v = 0.05; v < 1.0; v += 0.05)
    EXPECT_NEAR(speedToStopWithin(stoppingDistance(v, 0.7, 0.15), 0.7, 0.15), v, 1e-12);
  EXPECT_NEAR(speedToStopWithin(0.25, 0.5, 0.0), 0.5, kExact);  // v = sqrt(2 a d)
  EXPECT_EQ(speedToStopWithin(-0.1, 0.5, 0.2), 0.0);
  EXPECT_TRUE(std::isinf(speedToStopWithin(kInfinity, 0.5, 0.2)));
}

TEST(ScanPoints, BeamsToMapPointsSkippingNoReturns)
{
  const float inf = std::numeric_limits<float>::infinity();
  // Laser at (1, 2) facing +y; beams at -90, 0, +90 degrees from it.
  const std::vector<Point2D> points =
      scanPoints({1.0, 2.0, M_PI / 2.0}, -M_PI / 2.0, M_PI / 2.0, {1.0F, inf, 0.5F}, 0.05, 6.0);
  ASSERT_EQ(points.size(), 2u);
  EXPECT_NEAR(points[0].x, 2.0, 1e-6);  // along +x
  EXPECT_NEAR(points[0].y, 2.0, 1e-6);
  EXPECT_NEAR(points[1].x, 0.5, 1e-6);  // along -x
  EXPECT_NEAR(points[1].y, 2.0, 1e-6);
  EXPECT_TRUE(scanPoints({}, 0.0, 0.1, {0.01F, 7.0F}, 0.05, 6.0).empty());
}

TEST(UnexplainedPoints, WallPointsAreExplainedByTheMap)
{
  OccupancyGrid grid(80, 80, 0.05, Pose2D{0.0, 0.0, 0.0});
  for (int row = 0; row < 80; ++row)
    for (int col = 50; col < 80; ++col)
      grid.set({col, row}, kOccupiedCell);
  const std::vector<Point2D> points{{2.5, 1.0}, {2.45, 1.0}, {2.3, 1.0}, {1.0, 1.0}};
  const std::vector<Point2D> left = unexplainedPoints(points, &grid, 65, 0.1);
  ASSERT_EQ(left.size(), 2u);  // the wall face and 5 cm before it are the wall
  EXPECT_NEAR(left[0].x, 2.3, kExact);
  EXPECT_NEAR(left[1].x, 1.0, kExact);
  EXPECT_EQ(unexplainedPoints(points, nullptr, 65, 0.1).size(), points.size());
}

TEST(MarkPoints, MarksTheCellsHoldingThePoints)
{
  OccupancyGrid grid(10, 10, 0.1, Pose2D{0.0, 0.0, 0.0});
  markPoints({{0.25, 0.35}, {0.95, 0.05}, {-0.1, 0.5}, {1.2, 0.5}}, grid);
  int marked = 0;
  for (const std::int8_t cell : grid.data())
    marked += cell == kOccupiedCell;
  EXPECT_EQ(marked, 2) << "the two points off the grid are skipped";
  EXPECT_EQ(grid.at({2, 3}), kOccupiedCell);
  EXPECT_EQ(grid.at({9, 0}), kOccupiedCell);
}

TEST(FreePathLength, StraightLineToAPointAhead)
{
  const StraightReference line(3.0, 10.0);  // peak 0.45 m/s: samples <= 9 mm apart
  const double bisection = 1e-5;            // 2^-12 of a sample
  // The disc of 0.3 m first holds (2, 0) at x = 1.7: 1.7 m of path.
  EXPECT_NEAR(freePathLength(line, 0.0, 5.0, 0.3, {{2.0, 0.0}}, kSampleTime), 1.7, bisection);
  // From half-way (x = 1.5 at t = 5 s): 0.2 m.
  EXPECT_NEAR(freePathLength(line, 5.0, 5.0, 0.3, {{2.0, 0.0}}, kSampleTime), 0.2, bisection);
  // Beside the corridor, behind the robot, beyond the horizon or the trajectory's end: none.
  EXPECT_TRUE(std::isinf(freePathLength(line, 0.0, 5.0, 0.3, {{2.0, 0.31}}, kSampleTime)));
  EXPECT_TRUE(std::isinf(freePathLength(line, 5.0, 5.0, 0.3, {{1.0, 0.0}}, kSampleTime)));
  EXPECT_TRUE(std::isinf(freePathLength(line, 0.0, 1.0, 0.3, {{2.0, 0.0}}, kSampleTime)));
  EXPECT_TRUE(std::isinf(freePathLength(line, 0.0, 5.0, 0.3, {{3.4, 0.0}}, kSampleTime)));
}

/// After the robot touched an obstacle, the obstacle check held it for about
/// two minutes: the points already inside the disc blocked every trajectory from there, the
/// detour away from them included.
TEST(FreePathLength, APointAlreadyTouchedBlocksOnlyTheWayTowardsIt)
{
  const StraightReference line(3.0, 10.0);  // from (0, 0) along +x
  // Behind the start, inside the disc: driving away is free.
  EXPECT_TRUE(std::isinf(freePathLength(line, 0.0, 5.0, 0.3, {{-0.25, 0.0}}, kSampleTime)));
  EXPECT_TRUE(std::isinf(freePathLength(line, 0.0, 5.0, 0.3, {{-0.1, 0.28}}, kSampleTime)));
  // Ahead, inside the disc: driving into it is blocked at once (within the approach slack).
  EXPECT_LT(freePathLength(line, 0.0, 5.0, 0.3, {{0.25, 0.0}}, kSampleTime), 0.01);
  // A touched point behind does not hide one ahead.
  EXPECT_NEAR(freePathLength(line, 0.0, 5.0, 0.3, {{-0.25, 0.0}, {2.0, 0.0}}, kSampleTime), 1.7,
              1e-5);
}

TEST(FreePathLength, CircleArcToAPointOnIt)
{
  // Radius 1 about (0, 1) at 0.5 m/s; (1, 1) is a quarter circle on. The disc of r = 0.3 first
  // holds it when the chord 2 sin(dphi / 2) equals r: arc pi/2 - 2 asin(r / 2).
  const CircleReference circle(1.0, 0.5, 20.0);
  const double expected = M_PI / 2.0 - 2.0 * std::asin(0.15);
  // Each 1 cm stretch counts as straight: the chord is shorter than the arc by ~ 1e-5 of it.
  EXPECT_NEAR(freePathLength(circle, 0.0, 5.0, 0.3, {{1.0, 1.0}}, kSampleTime), expected,
              2e-5 * expected);
}

TEST(ObstacleGuard, BrakesStopsWaitsResumesAndReportsABlockage)
{
  ObstacleGuardParams params;
  ObstacleGuard guard(params, 1.0);
  EXPECT_TRUE(std::isinf(guard.update(kInfinity, 0.0)));
  EXPECT_EQ(guard.state(), GuardState::kClear);
  // An obstacle 1 m ahead: the cap is the braking curve to stop_distance before it.
  EXPECT_NEAR(guard.update(1.0, 0.1),
              speedToStopWithin(1.0 - params.stop_distance, params.deceleration, params.latency),
              kExact);
  EXPECT_EQ(guard.state(), GuardState::kSlowing);
  // Within a centimetre of the stop point it counts as stopped (the braking curve ends there).
  const double last_centimetre = speedToStopWithin(0.01, params.deceleration, params.latency);
  EXPECT_NEAR(guard.update(params.stop_distance + 0.005, 1.0),
              speedToStopWithin(0.005, params.deceleration, params.latency), kExact);
  EXPECT_EQ(guard.state(), GuardState::kStopped);
  // Noise that frees some room does not make it drive on: at most the last centimetre's speed.
  EXPECT_LE(guard.update(params.stop_distance + 0.5 * params.resume_distance, 2.0),
            last_centimetre);
  EXPECT_EQ(guard.state(), GuardState::kStopped);
  EXPECT_EQ(guard.update(params.stop_distance, 1.0 + params.replan_timeout + 0.1), 0.0);
  EXPECT_EQ(guard.state(), GuardState::kBlocked);
  EXPECT_NEAR(guard.stoppedSince(), 1.0, kExact);
  // The obstacle is gone: no cap (the controller ramps the reference back up).
  EXPECT_TRUE(std::isinf(guard.update(kInfinity, 9.0)));
  EXPECT_EQ(guard.state(), GuardState::kClear);
}

std::string validationMessage(const ObstacleGuardParams& params, double max_acceleration)
{
  return invalidArgumentMessage([&] { params.validate(max_acceleration); });
}

TEST(ObstacleGuardParams, ValidateNamesTheParameter)
{
  EXPECT_EQ(validationMessage(ObstacleGuardParams(), 1.0), "");
  ObstacleGuardParams params;
  params.deceleration = 1.5;
  EXPECT_NE(validationMessage(params, 1.0).find("obstacle_deceleration"), std::string::npos);
  EXPECT_EQ(validationMessage(params, 0.0), "") << "no acceleration limit: any deceleration";
  params = ObstacleGuardParams();
  params.deceleration = 0.0;
  EXPECT_NE(validationMessage(params, 1.0).find("obstacle_deceleration"), std::string::npos);
  params = ObstacleGuardParams();
  params.latency = -0.1;
  EXPECT_NE(validationMessage(params, 1.0).find("obstacle_latency"), std::string::npos);
  params = ObstacleGuardParams();
  params.resume_distance = 0.0;
  EXPECT_NE(validationMessage(params, 1.0).find("obstacle_resume_distance"), std::string::npos);
  params = ObstacleGuardParams();
  params.replan_timeout = 0.0;
  EXPECT_NE(validationMessage(params, 1.0).find("replan_timeout"), std::string::npos);
  params = ObstacleGuardParams();
  params.scan_timeout = 0.0;
  EXPECT_NE(validationMessage(params, 1.0).find("scan_timeout"), std::string::npos);
  params = ObstacleGuardParams();
  params.map_tolerance = -1.0;
  EXPECT_NE(validationMessage(params, 1.0).find("obstacle_map_tolerance"), std::string::npos);
}

TEST(ObstacleLoop, StopsBeforeAnObstacleOnThePathAndResumesWhenItGoes)
{
  // 4 m in 12 s (peak 0.5 m/s); a 0.15 m post at x = 2.5 m: contact would be at x = 2.15 m.
  ObstacleLoop loop(std::make_shared<StraightReference>(4.0, 12.0));
  loop.simulation().obstacles().add(Obstacle::circle("post", 2.5, 0.0, 0.15));
  ASSERT_TRUE(loop.runUntil(
      [&](ControlPhase) { return loop.guard().state() == GuardState::kStopped; }, 30.0));
  const double stopped_at = loop.time();
  loop.runUntil([](ControlPhase) { return false; }, stopped_at + 2.0);  // waits, does not creep
  const double x = loop.simulation().pose().x;
  EXPECT_LT(x, 2.15 - 0.02) << "clear of the post";
  EXPECT_GT(x, 2.15 - ObstacleGuardParams().stop_distance - 0.1) << "close to the stop point";
  EXPECT_EQ(loop.simulation().contacts(), 0);
  EXPECT_EQ(loop.guard().state(), GuardState::kStopped);
  // The braking curve asks for obstacle_deceleration; range noise between scans may ask for
  // more in single cycles, which the controller's acceleration limit bounds (1 %: the limit is
  // applied at the speed of the cycle's start, the trajectory's own slope adds to it).
  EXPECT_LE(loop.maxReferenceDeceleration(),
            1.01 * ControllerParams().limits.acceleration.max_linear);
  EXPECT_GT(loop.maxReferenceDeceleration(), 0.9 * ObstacleGuardParams().deceleration);

  loop.simulation().obstacles().remove("post");
  ASSERT_TRUE(
      loop.runUntil([](ControlPhase phase) { return phase == ControlPhase::kReached; }, 60.0));
  EXPECT_NEAR(loop.simulation().pose().x, 4.0, ControllerParams().xy_tolerance);
  EXPECT_EQ(loop.simulation().contacts(), 0);
}

TEST(ObstacleLoop, WithoutObstaclesTheTrajectoryIsNotDelayed)
{
  ObstacleLoop loop(std::make_shared<StraightReference>(4.0, 12.0));
  ASSERT_TRUE(
      loop.runUntil([](ControlPhase phase) { return phase != ControlPhase::kTracking; }, 30.0));
  EXPECT_NEAR(loop.time(), 12.0, 2.0 * ObstacleLoop::kControlPeriod);
  EXPECT_EQ(loop.guard().state(), GuardState::kClear);
}

}  // namespace
}  // namespace diff_drive_nav
