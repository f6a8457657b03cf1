#include <gtest/gtest.h>

#include "expect_rejected.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "diff_drive_nav/core/corner_check.h"

namespace diff_drive_nav
{
namespace
{
constexpr double kResolution = 0.02;  ///< [m/cell]
constexpr double kHalfWidth = 0.06;   ///< Half width of the free corridors [m]
/// Time step of the independent collision check of the result [s].
constexpr double kCheckStep = 1e-3;
constexpr double kRoundOff = 1e-9;

/// A 5 m x 5 m inflated map, blocked except for two corridors of half width kHalfWidth around
/// the L-shaped plan (1, 1) -> (4, 1) -> (4, 4): the spline's outward bulge at the corner
/// leaves them.
OccupancyGrid lCorridorMap()
{
  OccupancyGrid grid(250, 250, kResolution, Pose2D{0.0, 0.0, 0.0}, kOccupiedCell);
  for (int row = 0; row < grid.height(); ++row)
    for (int col = 0; col < grid.width(); ++col)
    {
      double x = 0.0, y = 0.0;
      grid.cellCenter({col, row}, x, y);
      const bool in_first =
          std::abs(y - 1.0) <= kHalfWidth && x >= 1.0 - kHalfWidth && x <= 4.0 + kHalfWidth;
      const bool in_second =
          std::abs(x - 4.0) <= kHalfWidth && y >= 1.0 - kHalfWidth && y <= 4.0 + kHalfWidth;
      if (in_first || in_second)
        grid.set({col, row}, kFreeCell);
    }
  return grid;
}

const std::vector<Eigen::Vector2d> kLPlan = {{1.0, 1.0}, {4.0, 1.0}, {4.0, 4.0}};

TEST(CornerCheck, FreeMeansKnownAndAtMostFifty)
{
  OccupancyGrid grid(3, 1, 1.0, Pose2D{0.0, 0.0, 0.0}, kFreeCell);
  grid.set({0, 0}, kMaxFreeCellValue);
  grid.set({1, 0}, kMaxFreeCellValue + 1);
  grid.set({2, 0}, kUnknownCell);
  EXPECT_TRUE(isFree(grid, {0.5, 0.5}));
  EXPECT_FALSE(isFree(grid, {1.5, 0.5}));
  EXPECT_FALSE(isFree(grid, {2.5, 0.5}));
  EXPECT_FALSE(isFree(grid, {-0.5, 0.5}));  // off the map
}

TEST(CornerCheck, SplineThroughTheCornerLeavesTheCorridor)
{
  const OccupancyGrid grid = lCorridorMap();
  const TrajectoryLimits limits;
  const SplineTrajectory plain = fitTimedTrajectory(kLPlan, 0.0, limits);
  EXPECT_FALSE(findDeviations(plain, kLPlan, grid, limits.max_linear_speed).empty());
}

TEST(CornerCheck, InsertsWaypointsUntilTheTrajectoryIsCollisionFree)
{
  const OccupancyGrid grid = lCorridorMap();
  const TrajectoryLimits limits;
  const CollisionFreeFit fit =
      fitCollisionFreeTrajectory(kLPlan, M_PI / 2.0, limits, grid, CornerCheckParams());
  EXPECT_TRUE(fit.remaining.empty());
  EXPECT_GT(fit.inserted_waypoints, 0u);
  EXPECT_EQ(fit.waypoints.size(), kLPlan.size() + fit.inserted_waypoints);
  // An independent check, every millisecond.
  for (double t = 0.0; t <= fit.trajectory.duration(); t += kCheckStep)
  {
    const Eigen::Vector2d point = fit.trajectory.evaluate(t).position;
    ASSERT_TRUE(isFree(grid, point))
        << "t = " << t << " at (" << point.x() << ", " << point.y() << ")";
  }
  // The plan's own waypoints are still passed, in order, first and last included.
  std::size_t next = 0;
  for (const Eigen::Vector2d& waypoint : fit.waypoints)
    if (next < kLPlan.size() && (waypoint - kLPlan[next]).norm() < kRoundOff)
      ++next;
  EXPECT_EQ(next, kLPlan.size());
  EXPECT_NEAR((fit.trajectory.waypoint(0) - kLPlan.front()).norm(), 0.0, kRoundOff);
  EXPECT_NEAR((fit.trajectory.evaluate(fit.trajectory.duration()).position - kLPlan.back()).norm(),
              0.0, kRoundOff);
}

TEST(CornerCheck, GivesUpAndReportsWhenNoSegmentMaySplit)
{
  CornerCheckParams params;
  params.min_split_length = 10.0;  // longer than every edge
  const CollisionFreeFit fit =
      fitCollisionFreeTrajectory(kLPlan, 0.0, TrajectoryLimits(), lCorridorMap(), params);
  EXPECT_FALSE(fit.remaining.empty());
  EXPECT_EQ(fit.inserted_waypoints, 0u);
  EXPECT_EQ(fit.waypoints.size(), kLPlan.size());
}

TEST(CornerCheck, IgnoresBlockedSpaceThePlanItselfCrosses)
{
  // A straight plan through a blocked block: the spline follows the line exactly, every blocked
  // sample has a blocked edge point too, so nothing is the spline's fault.
  OccupancyGrid grid(100, 100, 0.05, Pose2D{0.0, 0.0, 0.0}, kFreeCell);
  for (int col = 40; col < 60; ++col)
    for (int row = 0; row < 100; ++row)
      grid.set({col, row}, kOccupiedCell);
  const std::vector<Eigen::Vector2d> line = {{0.5, 2.5}, {2.5, 2.5}, {4.5, 2.5}};
  const CollisionFreeFit fit =
      fitCollisionFreeTrajectory(line, 0.0, TrajectoryLimits(), grid, CornerCheckParams());
  EXPECT_TRUE(fit.remaining.empty());
  EXPECT_EQ(fit.inserted_waypoints, 0u);
}

TEST(CornerCheckParams, RejectsBadValuesNamingThem)
{
  CornerCheckParams params;
  EXPECT_NO_THROW(params.validate());
  params.max_corner_rounds = 0;
  expectRejected(params, "max_corner_rounds");
  params = CornerCheckParams();
  params.min_split_length = -1.0;
  expectRejected(params, "min_split_length");
}

}  // namespace
}  // namespace diff_drive_nav
