// PrmPlanner::updateMap: after a sequence of map changes the followed roadmap is admissible on
// the new map (against the exact checks of a planner built on it), every connected pair is
// solved within a small factor of the rebuilt planner's length, and nothing far from the
// change is placed again.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "diff_drive_nav/core/footprint.h"
#include "diff_drive_nav/planning/prm_planner.h"
#include "prm_test_params.h"

namespace diff_drive_nav
{
namespace
{
const InflationParams kRobot{0.2, false, 65, 0.03, false};        // required clearance 0.23 m
const InflationParams kMappingRobot{0.2, true, 65, 0.03, false};  // unknown is free

/// 20 m x 12 m at 0.1 m: two rooms joined by a door, the right third unknown.
OccupancyGrid startMap()
{
  OccupancyGrid map(200, 120, 0.1, {});
  for (int row = 0; row < 120; ++row)
    for (int col = 99; col <= 100; ++col)
      if (row < 50 || row >= 62)
        map.set({col, row}, kOccupiedCell);
  for (int row = 0; row < 120; ++row)
    for (int col = 140; col < 200; ++col)
      map.set({col, row}, kUnknownCell);
  return map;
}

void fill(OccupancyGrid& map, int col0, int row0, int col1, int row1, std::int8_t value)
{
  for (int row = row0; row < row1; ++row)
    for (int col = col0; col < col1; ++col)
      map.set({col, row}, value);
}

/// Every node admissible and every edge free on `map` by the exact checks of a planner built
/// on it, and by dense sampling of the disc against the map's obstacle cells.
void expectRoadmapAdmissible(const PrmPlanner& updated, const PrmPlanner& rebuilt,
                             const OccupancyGrid& map, double radius)
{
  const std::vector<Point2D> nodes = updated.roadmapNodes();
  for (std::size_t i = 0; i < nodes.size(); ++i)
    ASSERT_TRUE(rebuilt.isAdmissible(nodes[i]))
        << "node " << i << " at " << nodes[i].x << ", " << nodes[i].y;
  for (const auto& [a, b] : updated.roadmapEdges())
  {
    ASSERT_TRUE(rebuilt.isSegmentFree(nodes[a], nodes[b]))
        << "edge " << nodes[a].x << ", " << nodes[a].y << " - " << nodes[b].x << ", " << nodes[b].y;
    const double length = std::hypot(nodes[b].x - nodes[a].x, nodes[b].y - nodes[a].y);
    const int samples = static_cast<int>(length / (map.resolution() / 10.0)) + 1;
    for (int k = 0; k <= samples; ++k)
    {
      const double t = static_cast<double>(k) / samples;
      ASSERT_FALSE(discHitsObstacle(map, nodes[a].x + t * (nodes[b].x - nodes[a].x),
                                    nodes[a].y + t * (nodes[b].y - nodes[a].y), radius, 65));
    }
  }
}

/// Seeded pairs of admissible points: every pair the grid connects is solved on the updated
/// roadmap, collision-free, and no longer than a small factor of the rebuilt planner's path.
void expectConnectedPairsSolved(PrmPlanner& updated, PrmPlanner& rebuilt, const OccupancyGrid& map,
                                unsigned seed, int& connected_pairs)
{
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> x(0.0, map.width() * map.resolution());
  std::uniform_real_distribution<double> y(0.0, map.height() * map.resolution());
  int pairs = 0;
  for (int tries = 0; tries < 2000 && pairs < 20; ++tries)
  {
    const Point2D a{x(random), y(random)}, b{x(random), y(random)};
    if (!rebuilt.isAdmissible(a) || !rebuilt.isAdmissible(b))
      continue;
    ++pairs;
    ASSERT_EQ(updated.areConnected(a, b), rebuilt.areConnected(a, b));
    if (!rebuilt.areConnected(a, b))
      continue;
    ++connected_pairs;
    const PlanResult on_updated = updated.plan({a.x, a.y, 0.0}, {b.x, b.y, 0.0});
    const PlanResult on_rebuilt = rebuilt.plan({a.x, a.y, 0.0}, {b.x, b.y, 0.0});
    ASSERT_TRUE(on_updated.success) << on_updated.failure_reason;
    ASSERT_TRUE(on_rebuilt.success) << on_rebuilt.failure_reason;
    EXPECT_LE(on_updated.length, 1.1 * on_rebuilt.length)
        << "from " << a.x << ", " << a.y << " to " << b.x << ", " << b.y;
    for (std::size_t i = 1; i < on_updated.waypoints.size(); ++i)
    {
      const Pose2D& p = on_updated.waypoints[i - 1];
      const Pose2D& q = on_updated.waypoints[i];
      const int samples = static_cast<int>(std::hypot(q.x - p.x, q.y - p.y) / 0.01) + 1;
      for (int k = 0; k <= samples; ++k)
      {
        const double t = static_cast<double>(k) / samples;
        ASSERT_FALSE(discHitsObstacle(map, p.x + t * (q.x - p.x), p.y + t * (q.y - p.y), 0.23, 65));
      }
    }
  }
  EXPECT_EQ(pairs, 20);
}

TEST(PrmMapUpdate, TheFollowedRoadmapStaysAdmissibleAndCompleteOverASequenceOfChanges)
{
  OccupancyGrid map = startMap();
  PrmPlanner updated(map, kRobot, testParams());
  updated.buildRoadmap();
  // A wall across the left room, the unknown third revealed (free, with a block in it), a
  // second door cut into the middle wall, and the first wall half removed again.
  std::vector<OccupancyGrid> maps;
  fill(map, 30, 20, 32, 120, kOccupiedCell);
  maps.push_back(map);
  fill(map, 140, 0, 200, 120, kFreeCell);
  fill(map, 160, 40, 175, 80, kOccupiedCell);
  maps.push_back(map);
  fill(map, 99, 90, 101, 102, kFreeCell);
  maps.push_back(map);
  fill(map, 30, 70, 32, 120, kFreeCell);
  maps.push_back(map);
  int connected_pairs = 0;
  for (std::size_t step = 0; step < maps.size(); ++step)
  {
    SCOPED_TRACE("step " + std::to_string(step));
    const MapUpdateStats stats = updated.updateMap(maps[step]);
    EXPECT_FALSE(stats.rebuilt) << stats.rebuild_reason;
    EXPECT_GT(stats.changed_cells, 0u);
    EXPECT_GT(stats.kept_nodes, 0u);
    EXPECT_GT(stats.removed_nodes, 0u);
    PrmPlanner rebuilt(maps[step], kRobot, testParams());
    rebuilt.buildRoadmap();
    expectRoadmapAdmissible(updated, rebuilt, maps[step], 0.23);
    expectConnectedPairsSolved(updated, rebuilt, maps[step], 11 + step, connected_pairs);
    // The queries' repairs join the roadmap: admissible too.
    expectRoadmapAdmissible(updated, rebuilt, maps[step], 0.23);
  }
  EXPECT_GT(connected_pairs, 40);
}

TEST(PrmMapUpdate, NodesFarFromTheChangeAreKeptAndOnlyTheRegionIsPlacedAgain)
{
  const OccupancyGrid before = startMap();
  PrmPlanner updated(before, kRobot, testParams());
  updated.buildRoadmap();
  const std::vector<Point2D> old_nodes = updated.roadmapNodes();
  OccupancyGrid after = before;
  fill(after, 20, 20, 24, 24, kOccupiedCell);  // a 0.4 m block in the left room
  const MapUpdateStats stats = updated.updateMap(after);
  ASSERT_FALSE(stats.rebuilt) << stats.rebuild_reason;
  EXPECT_EQ(stats.changed_cells, 16u);

  // Distance from a point to the block's square [m]; the reach in metres.
  const auto to_block = [](const Point2D& p)
  {
    const double dx = std::max({2.0 - p.x, 0.0, p.x - 2.4});
    const double dy = std::max({2.0 - p.y, 0.0, p.y - 2.4});
    return std::hypot(dx, dy);
  };
  const double reach = 0.23 + 0.1 * PrmPlanner::kNodeReach;
  std::size_t far = 0, near = 0;
  const std::vector<Point2D> new_nodes = updated.roadmapNodes();
  for (const Point2D& p : old_nodes)
  {
    if (to_block(p) > reach + 0.1)
    {
      ++far;
      EXPECT_TRUE(std::any_of(new_nodes.begin(), new_nodes.end(),
                              [&](const Point2D& q)
                              { return std::hypot(p.x - q.x, p.y - q.y) < 1e-9; }))
          << "node at " << p.x << ", " << p.y << " was not kept";
    }
    else if (to_block(p) <= reach - 0.1)
    {
      ++near;
    }
  }
  EXPECT_GE(stats.kept_nodes, far);
  EXPECT_LE(stats.kept_nodes, old_nodes.size() - near);
  EXPECT_GE(stats.removed_nodes, near);
  EXPECT_LE(stats.removed_nodes, old_nodes.size() - far);
  // Only the region is sampled again: its share of num_samples and the block's corners.
  EXPECT_LT(stats.added_nodes, 40u);
  EXPECT_LT(stats.affected_cells, stats.free_cells / 20);
  for (std::size_t i = stats.kept_nodes; i < new_nodes.size(); ++i)
    EXPECT_LE(to_block(new_nodes[i]), reach + 0.1) << "added node " << i << " outside the region";
}

TEST(PrmMapUpdate, AGrownMapIsFollowedAtItsWholeCellOffset)
{
  // As the mapping localizer grows its grid: the old cells keep their place, the origin moves
  // by whole cells; the new border region is unknown (free to the planner in mapping mode).
  OccupancyGrid before(200, 120, 0.05, {1.0, 2.0, 0.0});
  fill(before, 80, 0, 82, 90, kOccupiedCell);
  OccupancyGrid after(220, 130, 0.05, {1.0 - 10 * 0.05, 2.0 - 5 * 0.05, 0.0}, kUnknownCell);
  for (int row = 0; row < 120; ++row)
    for (int col = 0; col < 200; ++col)
      after.set({col + 10, row + 5}, before.at({col, row}));
  fill(after, 214, 0, 216, 100, kOccupiedCell);  // a wall seen beyond the old border
  PrmPlanner updated(before, kMappingRobot, testParams());
  updated.buildRoadmap();
  const std::vector<Point2D> old_nodes = updated.roadmapNodes();
  const MapUpdateStats stats = updated.updateMap(after);
  ASSERT_FALSE(stats.rebuilt) << stats.rebuild_reason;
  EXPECT_GT(stats.kept_nodes, 0u);
  const std::vector<Point2D> new_nodes = updated.roadmapNodes();
  for (std::size_t i = 0; i < stats.kept_nodes; ++i)  // kept nodes come first, in their order
    EXPECT_TRUE(std::any_of(old_nodes.begin(), old_nodes.end(),
                            [&](const Point2D& p) {
                              return std::hypot(p.x - new_nodes[i].x, p.y - new_nodes[i].y) < 1e-9;
                            }))
        << "kept node " << i << " moved";
  PrmPlanner rebuilt(after, kMappingRobot, testParams());
  rebuilt.buildRoadmap();
  expectRoadmapAdmissible(updated, rebuilt, after, 0.23);
  int connected_pairs = 0;
  expectConnectedPairsSolved(updated, rebuilt, after, 5, connected_pairs);
  EXPECT_GT(connected_pairs, 10);
}

TEST(PrmMapUpdate, AnotherGridOrALargeChangeIsBuiltAnew)
{
  const OccupancyGrid before = startMap();
  PrmPlanner planner(before, kRobot, testParams());
  planner.buildRoadmap();
  OccupancyGrid finer(400, 240, 0.05, {});
  const MapUpdateStats other_grid = planner.updateMap(finer);
  EXPECT_TRUE(other_grid.rebuilt);
  EXPECT_NE(other_grid.rebuild_reason.find("whole-cell offset"), std::string::npos);
  OccupancyGrid shifted_by_half(200, 120, 0.1, {0.05, 0.0, 0.0});
  PrmPlanner second(before, kRobot, testParams());
  second.buildRoadmap();
  EXPECT_TRUE(second.updateMap(shifted_by_half).rebuilt);
  // Most of the map changes: rebuilt, with the figures in the reason.
  OccupancyGrid cluttered = before;
  for (int row = 0; row < 120; row += 6)
    for (int col = 0; col < 140; col += 6)
      cluttered.set({col, row}, kOccupiedCell);
  PrmPlanner third(before, kRobot, testParams());
  third.buildRoadmap();
  const MapUpdateStats large = third.updateMap(cluttered);
  EXPECT_TRUE(large.rebuilt);
  EXPECT_GT(large.affected_cells, PrmPlanner::kMaxAffectedShare * large.free_cells);
  EXPECT_NE(large.rebuild_reason.find("free cells"), std::string::npos) << large.rebuild_reason;
  // Either way the result is the planner a fresh build on the new map would be.
  PrmPlanner fresh(cluttered, kRobot, testParams());
  fresh.buildRoadmap();
  EXPECT_EQ(third.roadmapNodes().size(), fresh.roadmapNodes().size());
  EXPECT_EQ(third.roadmapEdges().size(), fresh.roadmapEdges().size());
}

}  // namespace
}  // namespace diff_drive_nav
