#include <gtest/gtest.h>

#include "expect_rejected.h"

#include <cmath>
#include <vector>

#include "diff_drive_nav/core/braking.h"
#include "diff_drive_nav/core/corner_check.h"
#include "diff_drive_nav/core/time_allocation.h"

namespace diff_drive_nav
{
namespace
{
constexpr double kDeceleration = 0.5;  ///< [m/s^2]
constexpr double kSamplePeriod = 0.1;  ///< [s]
constexpr double kCheckStep = 1e-3;    ///< time step of the checks of the result [s]

/// A straight trajectory along +x from (0, 0) to (6, 0), from rest to rest: it cruises at
/// max_linear_speed (0.5 m/s) in the middle.
SplineTrajectory straightTrajectory()
{
  return fitTimedTrajectory(densifyWaypoints({{0.0, 0.0}, {6.0, 0.0}}, kDefaultKnotSpacing), 0.0,
                            TrajectoryLimits{});
}

/// An L: (0, 0) -> (3, 0) -> (3, 3), rounded at the corner by the spline.
SplineTrajectory lTrajectory()
{
  return fitTimedTrajectory(
      densifyWaypoints({{0.0, 0.0}, {3.0, 0.0}, {3.0, 3.0}}, kDefaultKnotSpacing), 0.0,
      TrajectoryLimits{});
}

/// Distance from point to the nearest sample of the trajectory's path after `from` [m].
double distanceToPath(const SplineTrajectory& trajectory, double from, const Eigen::Vector2d& p)
{
  double best = INFINITY;
  for (double t = from; t <= trajectory.duration(); t += kCheckStep)
    best = std::min(best, (trajectory.evaluate(t).position - p).norm());
  return best;
}

TEST(Braking, StartsAsTheReferenceMovesAndStopsInTheBrakingDistance)
{
  const SplineTrajectory in_force = straightTrajectory();
  const double clock = 0.5 * in_force.duration();  // cruising
  const TrajectoryPoint reference = in_force.evaluate(clock);
  const double v0 = reference.linear_speed;
  ASSERT_GT(v0, 0.45);  // about max_linear_speed
  const SplineTrajectory braked = brakeAlong(in_force, clock, 1.0, kDeceleration, kSamplePeriod);
  ASSERT_FALSE(braked.empty());
  const TrajectoryPoint first = braked.evaluate(0.0);
  EXPECT_NEAR((first.position - reference.position).norm(), 0.0, 1e-9);
  EXPECT_NEAR((first.velocity - reference.velocity).norm(), 0.0, 1e-9);
  // v0 / a to rest, v0^2 / (2 a) further along +x (the trajectory cruises there).
  EXPECT_NEAR(braked.duration(), v0 / kDeceleration, 1e-9);
  const TrajectoryPoint last = braked.evaluate(braked.duration());
  EXPECT_NEAR(last.linear_speed, 0.0, 1e-9);
  EXPECT_NEAR(last.position.x() - reference.position.x(), v0 * v0 / (2.0 * kDeceleration), 1e-3);
  EXPECT_NEAR(last.position.y(), 0.0, 1e-9);
  // The speed falls monotonically at about the deceleration.
  double previous = first.linear_speed;
  for (double t = kCheckStep; t <= braked.duration(); t += kCheckStep)
  {
    const TrajectoryPoint p = braked.evaluate(t);
    EXPECT_LE(p.linear_speed, previous + 1e-9) << "t = " << t;
    EXPECT_NEAR(p.linear_speed, v0 - kDeceleration * t, 0.01) << "t = " << t;
    previous = p.linear_speed;
  }
}

// The obstacle check had slowed the reference to a crawl: braked at the trajectory's own speed,
// it went on a quarter of a metre, into the obstacle, where the plan from rest then started.
TEST(Braking, AReferenceTheObstacleCheckSlowedBrakesFromItsOwnSpeed)
{
  const SplineTrajectory in_force = straightTrajectory();
  const double clock = 0.5 * in_force.duration();  // cruising
  const TrajectoryPoint reference = in_force.evaluate(clock);
  const double rate = 0.1;
  const double v0 = rate * reference.linear_speed;  // what the robot follows
  const SplineTrajectory braked = brakeAlong(in_force, clock, rate, kDeceleration, kSamplePeriod);
  ASSERT_FALSE(braked.empty());
  const TrajectoryPoint first = braked.evaluate(0.0);
  EXPECT_NEAR((first.position - reference.position).norm(), 0.0, 1e-9);
  EXPECT_NEAR((first.velocity - rate * reference.velocity).norm(), 0.0, 1e-9);
  EXPECT_NEAR(braked.duration(), v0 / kDeceleration, 1e-9);
  const TrajectoryPoint last = braked.evaluate(braked.duration());
  EXPECT_NEAR(last.linear_speed, 0.0, 1e-9);
  EXPECT_NEAR(last.position.x() - reference.position.x(), v0 * v0 / (2.0 * kDeceleration), 1e-4);
  for (const double bad : {0.0, -0.5, 1.5, std::nan("")})
    expectInvalidArgumentNaming([&] { brakeAlong(in_force, clock, bad, 0.5, 0.1); }, "rate");
}

TEST(Braking, StaysOnThePathThroughACurve)
{
  const SplineTrajectory in_force = lTrajectory();
  // Start braking just before the corner: the braked reference must follow the curve.
  double clock = 0.0;
  while (in_force.evaluate(clock).position.x() < 2.8)
    clock += 0.01;
  const SplineTrajectory braked = brakeAlong(in_force, clock, 1.0, kDeceleration, kSamplePeriod);
  ASSERT_FALSE(braked.empty());
  for (double t = 0.0; t <= braked.duration(); t += 0.01)
    EXPECT_LT(distanceToPath(in_force, clock, braked.evaluate(t).position), 1e-3) << "t = " << t;
  EXPECT_LT(braked.evaluate(braked.duration()).linear_speed, 1e-9);
}

TEST(Braking, ATrajectoryEndingSoonerBrakesByItself)
{
  const SplineTrajectory in_force = straightTrajectory();
  // 0.3 s from its end the trajectory brakes at up to its 0.5 m/s^2, the speed about 0.15 m/s:
  // braking at 0.1 m/s^2 would take 1.5 s and advance 0.75 s on it, so its own rest comes first.
  const double clock = in_force.duration() - 0.3;
  const SplineTrajectory braked = brakeAlong(in_force, clock, 1.0, 0.1, kSamplePeriod);
  ASSERT_FALSE(braked.empty());
  EXPECT_NEAR(braked.duration(), 0.3, 1e-9);
  EXPECT_NEAR((braked.evaluate(braked.duration()).position - Eigen::Vector2d(6.0, 0.0)).norm(), 0.0,
              1e-9);
  for (double t = 0.0; t <= braked.duration(); t += 0.01)
    EXPECT_NEAR((braked.evaluate(t).position - in_force.evaluate(clock + t).position).norm(), 0.0,
                1e-4)
        << "t = " << t;
}

TEST(Braking, AtRestThereIsNothingToBrake)
{
  const SplineTrajectory in_force = straightTrajectory();
  EXPECT_TRUE(brakeAlong(in_force, 0.0, 1.0, kDeceleration, kSamplePeriod).empty());
  EXPECT_TRUE(brakeAlong(in_force, in_force.duration(), 1.0, kDeceleration, kSamplePeriod).empty());
}

TEST(Braking, BadInputIsNamed)
{
  const SplineTrajectory in_force = straightTrajectory();
  expectInvalidArgumentNaming([&] { brakeAlong(SplineTrajectory(), 0.0, 1.0, 0.5, 0.1); }, "empty");
  expectInvalidArgumentNaming([&] { brakeAlong(in_force, -1.0, 1.0, 0.5, 0.1); }, "clock");
  expectInvalidArgumentNaming([&] { brakeAlong(in_force, 1.0, 1.0, 0.0, 0.1); }, "deceleration");
  expectInvalidArgumentNaming([&] { brakeAlong(in_force, 1.0, 1.0, 0.5, 0.0); }, "sample_period");
  OccupancyGrid grid(10, 10, 0.1, Pose2D{0.0, 0.0, 0.0}, kFreeCell);
  expectInvalidArgumentNaming([&] { firstBlockedPoint(in_force, grid, 0.0, 0.0); },
                              "max_linear_speed");
}

TEST(Braking, FirstBlockedPointAndSegmentCheck)
{
  // Free 8 m x 2 m, a wall cell column at x in [5.0, 5.1).
  OccupancyGrid grid(80, 20, 0.1, Pose2D{-1.0, -1.0, 0.0}, kFreeCell);
  for (int row = 0; row < grid.height(); ++row)
    grid.set({60, row}, kOccupiedCell);
  const SplineTrajectory in_force = straightTrajectory();
  const auto blocked = firstBlockedPoint(in_force, grid, 0.5, 0.0);
  ASSERT_TRUE(blocked.has_value());
  EXPECT_GE(blocked->x(), 5.0);
  EXPECT_LT(blocked->x(), 5.0 + 0.05 + 1e-9);  // within half a cell of the wall's face
  // With a clearance of 0.3 m, the first sample within 0.3 m of the wall cell.
  const auto near = firstBlockedPoint(in_force, grid, 0.5, 0.3);
  ASSERT_TRUE(near.has_value());
  EXPECT_NEAR(near->x(), 4.7, 0.03);
  const SplineTrajectory braked = brakeAlong(in_force, 2.0, 1.0, kDeceleration, kSamplePeriod);
  EXPECT_FALSE(firstBlockedPoint(braked, grid, 0.5, 0.3).has_value());

  EXPECT_TRUE(isSegmentClear(grid, {0.0, 0.0}, {4.0, 0.5}, 0.3));
  EXPECT_FALSE(isSegmentClear(grid, {0.0, 0.0}, {6.0, 0.5}, 0.0));
  EXPECT_FALSE(isSegmentClear(grid, {4.0, 0.0}, {4.8, 0.0}, 0.3));
  EXPECT_TRUE(isSegmentClear(grid, {4.0, 0.0}, {4.0, 0.0}, 0.3));
}

/// Time of the trajectory from rest through `waypoints` as the trajectory generator fits it [s].
double fittedTime(const std::vector<Eigen::Vector2d>& waypoints)
{
  return fitTimedTrajectory(densifyWaypoints(waypoints, kDefaultKnotSpacing), 0.0,
                            TrajectoryLimits{})
      .duration();
}

TEST(ShortcutFromRest, ARestPastThePlansStartGoesStraightToWhatItSees)
{
  // The braking overran the plan's start P by 0.26 m; the plan turns back past it (willow, the
  // 2.55 m plan timed at 47 s back through P).
  const OccupancyGrid open(100, 100, 0.1, Pose2D{30.0, 10.0, 0.0}, kFreeCell);
  const Eigen::Vector2d rest(39.4902, 15.5949), start(39.55, 15.85), goal(38.45, 13.55);
  const std::vector<Eigen::Vector2d> shortcut = shortcutFromRest(open, rest, {start, goal}, 0.22);
  ASSERT_EQ(shortcut.size(), 2u);
  EXPECT_EQ(shortcut.front(), rest);
  EXPECT_EQ(shortcut.back(), goal);
  const TrajectoryLimits limits;
  const double bound = (goal - rest).norm() / limits.max_linear_speed +
                       limits.max_linear_speed / limits.max_acceleration;
  EXPECT_LT(fittedTime(shortcut), 1.1 * bound);
  // What it replaces: back through P, the spline loops round it at a crawl.
  EXPECT_GT(fittedTime({rest, start, goal}), 4.0 * bound);
}

TEST(ShortcutFromRest, PastADoorItTakesTheFarthestClearPointOfTheFirstEdgeOutOfSight)
{
  // 10 m x 10 m, a corridor's north wall y in [3, 3.1) with a door x in [4, 5). The plan turns
  // north through the door: P (4.5, 2) -> W (4.5, 5) -> G (4.5, 8). The braking overran P along
  // the corridor to (5.2, 2): the door's east jamb hides W from there.
  OccupancyGrid grid(100, 100, 0.1, Pose2D{0.0, 0.0, 0.0}, kFreeCell);
  for (int col = 0; col < 100; ++col)
    if (col < 40 || col >= 50)
      grid.set({col, 30}, kOccupiedCell);
  const double clearance = 0.3;
  const Eigen::Vector2d rest(5.2, 2.0), start(4.5, 2.0), through(4.5, 5.0), goal(4.5, 8.0);
  ASSERT_TRUE(isSegmentClear(grid, start, through, clearance));
  ASSERT_FALSE(isSegmentClear(grid, rest, through, clearance));
  const std::vector<Eigen::Vector2d> shortcut =
      shortcutFromRest(grid, rest, {start, through, goal}, clearance);
  ASSERT_EQ(shortcut.size(), 4u);
  EXPECT_EQ(shortcut[0], rest);
  // On the edge P -> W, in sight, and as far as the sight goes (a centimetre on is not).
  const Eigen::Vector2d seen = shortcut[1];
  EXPECT_NEAR(seen.x(), 4.5, 1e-9);
  EXPECT_GT(seen.y(), 2.5);
  EXPECT_LT(seen.y(), 5.0);
  EXPECT_TRUE(isSegmentClear(grid, rest, seen, clearance));
  EXPECT_FALSE(isSegmentClear(grid, rest, seen + Eigen::Vector2d(0.0, 0.01), clearance));
  EXPECT_EQ(shortcut[2], through);
  EXPECT_EQ(shortcut[3], goal);
}

TEST(ShortcutFromRest, WithNothingInSightItKeepsThePlan)
{
  // An obstacle cell next to the rest point: it is within the clearance itself (the braking
  // stopped too near a wall seen late), so no straight segment from it is clear.
  OccupancyGrid grid(100, 100, 0.1, Pose2D{0.0, 0.0, 0.0}, kFreeCell);
  grid.set({12, 10}, kOccupiedCell);
  const Eigen::Vector2d rest(1.0, 1.0), start(1.5, 1.0), goal(5.0, 1.0);
  const std::vector<Eigen::Vector2d> kept = shortcutFromRest(grid, rest, {start, goal}, 0.3);
  ASSERT_EQ(kept.size(), 3u);
  EXPECT_EQ(kept[0], rest);
  EXPECT_EQ(kept[1], start);
  EXPECT_EQ(kept[2], goal);
  EXPECT_THROW(shortcutFromRest(grid, rest, {start}, 0.3), std::invalid_argument);
}

}  // namespace
}  // namespace diff_drive_nav
