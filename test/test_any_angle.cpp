// The exact any-angle reference (bench/any_angle_reference.h) against hand-made geometry, and the
// planner's paths against it on mazes and rooms: taut (within 1 % of the optimum), never
// shorter than it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "../bench/any_angle_reference.h"
#include "../bench/narrow_maps.h"
#include "diff_drive_nav/planning/prm_planner.h"

namespace diff_drive_nav
{
namespace
{
OccupancyGrid gridWith(int width, int height, const std::vector<CellIndex>& blocked)
{
  OccupancyGrid map(width, height, 1.0, Pose2D{});
  for (const CellIndex& cell : blocked)
    map.set(cell, kOccupiedCell);
  return map;
}

TEST(AnyAngleReference, CellsTouchingAtACornerLetNoLineThrough)
{
  // Cells (1, 1) and (2, 2) touch at the point (2, 2): the segment through it from cell (1, 2)
  // to cell (2, 1) is closed; with (2, 2) free it is open (it only touches (1, 1)'s corner).
  const AnyAngleReference both(gridWith(4, 4, {{1, 1}, {2, 2}}));
  EXPECT_FALSE(both.lineOfSight({1.5, 2.5}, {2.5, 1.5}));
  const AnyAngleReference one(gridWith(4, 4, {{1, 1}}));
  EXPECT_TRUE(one.lineOfSight({1.5, 2.5}, {2.5, 1.5}));
  // A line into a blocked cell is closed.
  EXPECT_FALSE(one.lineOfSight({0.5, 0.5}, {2.5, 2.5}));
}

TEST(AnyAngleReference, LinesAlongWallsAreOpenUnlessSqueezed)
{
  // A wall along the bottom row: its top edge y = 1 may be grazed.
  std::vector<CellIndex> wall;
  for (int c = 0; c < 6; ++c)
    wall.push_back({c, 0});
  EXPECT_TRUE(AnyAngleReference(gridWith(6, 4, wall)).lineOfSight({0.2, 1.0}, {5.8, 1.0}));
  // A blocked cell above the same edge closes it (the edge lies between two obstacles) ...
  std::vector<CellIndex> squeezed = wall;
  squeezed.push_back({3, 1});
  EXPECT_FALSE(AnyAngleReference(gridWith(6, 4, squeezed)).lineOfSight({0.2, 1.0}, {5.8, 1.0}));
  // ... a blocked cell below at x in [0, 1] and one above at x in [2, 3] leave a gap to change
  // sides in; above at x in [1, 2] they touch at (1, 1) and close it.
  EXPECT_TRUE(
      AnyAngleReference(gridWith(6, 4, {{0, 0}, {2, 1}})).lineOfSight({0.2, 1.0}, {3.8, 1.0}));
  EXPECT_FALSE(
      AnyAngleReference(gridWith(6, 4, {{0, 0}, {1, 1}})).lineOfSight({0.2, 1.0}, {3.8, 1.0}));
  // The map border counts as obstacle: its edge can be grazed from inside only.
  EXPECT_TRUE(AnyAngleReference(gridWith(6, 4, {})).lineOfSight({0.0, 0.5}, {0.0, 3.5}));
}

TEST(AnyAngleReference, ShortestPathBendsAtTheBoxCorners)
{
  // A box of cells x in [4, 6), y in [2, 8) on a 10 x 10 map; from (2, 5) to (8, 5) over its
  // top corners (4, 8) and (6, 8): 2 sqrt(2^2 + 3^2) + 2 (below is as long).
  std::vector<CellIndex> box;
  for (int c = 4; c < 6; ++c)
    for (int r = 2; r < 8; ++r)
      box.push_back({c, r});
  const AnyAngleReference reference(gridWith(10, 10, box));
  EXPECT_NEAR(reference.shortest({2.0, 5.0}, {8.0, 5.0}), 2.0 * std::sqrt(13.0) + 2.0, 1e-9);
  // A known path length only bounds the search: the same optimum.
  EXPECT_NEAR(reference.shortest({2.0, 5.0}, {8.0, 5.0}, 12.0), 2.0 * std::sqrt(13.0) + 2.0, 1e-9);
  // No path shorter than a too small bound.
  EXPECT_TRUE(std::isinf(reference.shortest({2.0, 5.0}, {8.0, 5.0}, 9.0)));
  // Visible pairs: the straight line.
  EXPECT_NEAR(reference.shortest({1.0, 1.0}, {1.0, 9.0}), 8.0, 1e-12);
}

TEST(AnyAngleReference, EnclosedGoalsHaveNoPath)
{
  // The goal cell (5, 5) walled in by its 8 neighbours.
  std::vector<CellIndex> ring;
  for (int c = 4; c <= 6; ++c)
    for (int r = 4; r <= 6; ++r)
      if (c != 5 || r != 5)
        ring.push_back({c, r});
  EXPECT_TRUE(
      std::isinf(AnyAngleReference(gridWith(10, 10, ring)).shortest({1.5, 1.5}, {5.5, 5.5})));
}

/// Plans between random free cell centres of the map (point robot, 1 m cells) and checks every
/// path against the exact optimum: never shorter, at most max_ratio longer, and the median at
/// most max_median longer.
void expectTautPaths(const OccupancyGrid& map, int queries, double max_ratio, unsigned seed,
                     double max_median = 1.01)
{
  const InflationParams point_robot{0.0, false, 65, 0.0, false};
  PrmParams params;
  params.num_samples = 300;
  PrmPlanner planner(map, point_robot, params);
  const AnyAngleReference reference(map);
  std::mt19937 random(seed);
  std::uniform_int_distribution<int> col(0, map.width() - 1), row(0, map.height() - 1);
  int planned = 0;
  std::vector<double> ratios;
  while (planned < queries)
  {
    const CellIndex a{col(random), row(random)}, b{col(random), row(random)};
    if (map.at(a) != kFreeCell || map.at(b) != kFreeCell)
      continue;
    const Pose2D start{a.col + 0.5, a.row + 0.5, 0.0}, goal{b.col + 0.5, b.row + 0.5, 0.0};
    const double optimum = reference.shortest({start.x, start.y}, {goal.x, goal.y});
    const PlanResult result = planner.plan(start, goal);
    ASSERT_EQ(result.success, std::isfinite(optimum)) << result.failure_reason;
    if (!result.success)
      continue;
    ++planned;
    ratios.push_back(result.length / optimum);
    EXPECT_GE(result.length, optimum - 1e-9) << "query " << planned;
    EXPECT_LE(result.length, max_ratio * optimum)
        << "query " << planned << ": " << result.length << " vs the optimum " << optimum;
  }
  std::sort(ratios.begin(), ratios.end());
  EXPECT_LE(ratios[ratios.size() / 2], max_median);
}

TEST(PrmPlannerTaut, MazePathsOfOneCellCorridorsAreWithinOnePercentOfTheOptimum)
{
  expectTautPaths(generateMaze(12, 1, 1.0, 7), 15, 1.01, 1);
}

TEST(PrmPlannerTaut, MazePathsOfTwoCellCorridorsAreWithinOnePercentOfTheOptimum)
{
  expectTautPaths(generateMaze(10, 2, 1.0, 8), 15, 1.01, 2);
}

TEST(PrmPlannerTaut, RoomPathsThroughOneCellDoorsAreWithinOnePercentOfTheOptimum)
{
  expectTautPaths(generateRooms(3, 14, 1, 1.0, 9), 15, 1.01, 3);
}

TEST(PrmPlannerTaut, RandomObstaclePathsAreWithinOnePercentOfTheOptimumAtTheMedian)
{
  // 25 % random obstacles: a convex corner at nearly every obstacle cell (some 4000 here). With
  // them thinned to a budget the paths took wrong ways between obstacles (2-3 % at the median).
  expectTautPaths(generateRandomObstacles(80, 0.25, 1.0, 11), 15, 1.15, 4);
}

}  // namespace
}  // namespace diff_drive_nav
