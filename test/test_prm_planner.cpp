// The PRM planner on synthetic maps: collision-free paths with exact endpoints, failures with
// reasons, roadmap growth and reuse, reproducibility.
#include <gtest/gtest.h>

#include "expect_rejected.h"

#include <cmath>

#include "diff_drive_nav/core/footprint.h"
#include "diff_drive_nav/planning/prm_planner.h"
#include "prm_test_params.h"

namespace diff_drive_nav
{
namespace
{
constexpr double kExact = 1e-9;

/// 10 m x 6 m at 0.1 m, a wall at x in [4.9, 5.1) with a 1 m door at y in [2.5, 3.5) unless
/// closed.
OccupancyGrid twoRooms(bool with_door, const Pose2D& origin = Pose2D{})
{
  OccupancyGrid map(100, 60, 0.1, origin);
  for (int row = 0; row < 60; ++row)
    for (int col = 49; col <= 50; ++col)
      if (!with_door || row < 25 || row >= 35)
        map.set({col, row}, kOccupiedCell);
  return map;
}

/// Checks the path by dense point sampling (independent of the planner's sphere tracing): the
/// disc of the required clearance around every sampled point misses every obstacle cell of the
/// map (the simulator's collision model, discHitsObstacle).
void expectCollisionFree(const OccupancyGrid& map, double radius, const PlanResult& result)
{
  const double step = map.resolution() / 20.0;
  for (std::size_t i = 1; i < result.waypoints.size(); ++i)
  {
    const Pose2D& a = result.waypoints[i - 1];
    const Pose2D& b = result.waypoints[i];
    const int samples = static_cast<int>(std::hypot(b.x - a.x, b.y - a.y) / step) + 1;
    for (int k = 0; k <= samples; ++k)
    {
      const double t = static_cast<double>(k) / samples;
      ASSERT_FALSE(discHitsObstacle(map, a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), radius, 65))
          << "segment " << i << " at t = " << t;
    }
  }
}

const InflationParams kRobot{0.2, false, 65, 0.0, false};  // required clearance 0.2 m

TEST(PrmPlanner, PlansThroughTheDoorWithExactEndpoints)
{
  const OccupancyGrid map = twoRooms(true);
  PrmPlanner planner(map, kRobot, testParams());
  const Pose2D start{1.0, 1.0, 0.3};
  const Pose2D goal{9.0, 1.0, -2.0};
  const PlanResult result = planner.plan(start, goal);
  ASSERT_TRUE(result.success) << result.failure_reason;
  ASSERT_GE(result.waypoints.size(), 3u);  // the wall is in the way
  EXPECT_NEAR(result.waypoints.front().x, start.x, kExact);
  EXPECT_NEAR(result.waypoints.front().y, start.y, kExact);
  EXPECT_NEAR(result.waypoints.front().theta, start.theta, kExact);
  EXPECT_NEAR(result.waypoints.back().x, goal.x, kExact);
  EXPECT_NEAR(result.waypoints.back().y, goal.y, kExact);
  EXPECT_NEAR(result.waypoints.back().theta, goal.theta, kExact);
  expectCollisionFree(map, 0.2, result);
  // No shorter than the straight line, which the wall blocks.
  EXPECT_GT(result.length, 8.0);
  EXPECT_NEAR(result.length, pathLength(result.waypoints), kExact);
  // Inner poses face along their outgoing segment.
  const Pose2D& p = result.waypoints[1];
  const Pose2D& q = result.waypoints[2];
  EXPECT_NEAR(p.theta, std::atan2(q.y - p.y, q.x - p.x), kExact);
}

TEST(PrmPlanner, AVisibleGoalIsTheStraightSegment)
{
  PrmPlanner planner(twoRooms(true), kRobot, testParams());
  const PlanResult result = planner.plan({1.0, 1.0, 0.0}, {4.0, 5.0, 1.0});
  ASSERT_TRUE(result.success) << result.failure_reason;
  EXPECT_EQ(result.waypoints.size(), 2u);
  EXPECT_NEAR(result.length, 5.0, kExact);
}

TEST(PrmPlanner, UnconnectedRoomsFailAtOnceFromTheGridComponents)
{
  // Before the grid's components, this query grew the roadmap to max_samples first.
  PrmParams params = testParams();
  params.max_samples = 1200;
  PrmPlanner planner(twoRooms(false), kRobot, params);
  EXPECT_FALSE(planner.areConnected({1.0, 1.0}, {9.0, 1.0}));
  EXPECT_TRUE(planner.areConnected({1.0, 1.0}, {4.0, 5.0}));
  const PlanResult result = planner.plan({1.0, 1.0, 0.0}, {9.0, 1.0, 0.0});
  EXPECT_FALSE(result.success);
  EXPECT_TRUE(result.waypoints.empty());
  EXPECT_NE(result.failure_reason.find("no path: start and goal are not connected"),
            std::string::npos)
      << result.failure_reason;
  EXPECT_EQ(result.roadmap_growths, 0);
  EXPECT_EQ(result.roadmap_nodes, 0u);  // not even built
}

TEST(PrmPlanner, AConnectedPairGetsAPathFromATooSparseRoadmap)
{
  // A corridor of zig-zag walls: one sample and one neighbour per node cannot connect it; the
  // grid's path repairs the roadmap (no growth), and the repair's nodes stay for later queries.
  OccupancyGrid map(120, 40, 0.1, {});
  for (int wall = 1; wall <= 5; ++wall)
    for (int row = 0; row < 40; ++row)
      if (wall % 2 ? row > 8 : row < 31)
        map.set({20 * wall, row}, kOccupiedCell);
  PrmParams params = testParams();
  params.num_samples = 1;
  params.max_neighbors = 1;
  PrmPlanner planner(map, kRobot, params);
  const Pose2D start{0.5, 3.5, 0.0}, goal{11.5, 0.5, 0.0};
  ASSERT_TRUE(planner.areConnected({start.x, start.y}, {goal.x, goal.y}));
  const PlanResult result = planner.plan(start, goal);
  ASSERT_TRUE(result.success) << result.failure_reason;
  EXPECT_EQ(result.roadmap_growths, 0);
  EXPECT_GT(result.roadmap_nodes, 1u + planner.cornerNodeCount());  // the repair's nodes
  expectCollisionFree(map, 0.2, result);
  const PlanResult again = planner.plan(start, goal);
  ASSERT_TRUE(again.success);
  EXPECT_EQ(again.roadmap_nodes, result.roadmap_nodes);  // the kept repair serves it
  EXPECT_NEAR(again.length, result.length, 1e-6);
}

TEST(PrmPlanner, NarrowCorridorsOfOneCellArePlannedForAPointRobot)
{
  // A serpentine of corridors one cell wide at 1 m cells, a point robot.
  OccupancyGrid map(41, 41, 1.0, {}, kOccupiedCell);
  for (int row = 1; row < 40; row += 2)
    for (int col = 1; col < 40; ++col)
      map.set({col, row}, kFreeCell);
  for (int row = 2; row < 40; row += 2)
    map.set({(row / 2) % 2 ? 39 : 1, row}, kFreeCell);
  PrmPlanner planner(map, {0.0, false, 65, 0.0, false}, testParams());
  const PlanResult result = planner.plan({1.5, 1.5, 0.0}, {1.5, 39.5, 0.0});
  ASSERT_TRUE(result.success) << result.failure_reason;
  expectCollisionFree(map, 0.0, result);
  // The shortest way runs the whole serpentine: 20 corridors of 38 m, 19 steps of 2 m, less
  // the cut corners.
  EXPECT_GT(result.length, 19 * 38.0);
  EXPECT_LT(result.length, 20 * 38.0 + 19 * 2.0);
}

TEST(PrmPlanner, APointRobotWrapsABlockWithinAHundredthOfACellOfTheOptimum)
{
  // A 10 x 10 block in a 40 x 40 m room at 1 m cells, a point robot, start and goal on either
  // side of it: the any-angle optimum runs over two of its corners, 2 sqrt(3^2 + 5^2) + 10 m.
  // The corner nodes sit 0.002 cells off the corners and are not cut: the path is within
  // 0.01 m of it.
  OccupancyGrid map(40, 40, 1.0, {});
  for (int row = 15; row < 25; ++row)
    for (int col = 15; col < 25; ++col)
      map.set({col, row}, kOccupiedCell);
  PrmPlanner planner(map, {0.0, false, 65, 0.0, false}, testParams());
  const PlanResult result = planner.plan({12.0, 20.0, 0.0}, {28.0, 20.0, 0.0});
  ASSERT_TRUE(result.success) << result.failure_reason;
  expectCollisionFree(map, 0.0, result);
  const double optimum = 2.0 * std::hypot(3.0, 5.0) + 10.0;
  EXPECT_GE(result.length, optimum - kExact);
  EXPECT_LT(result.length, optimum + 0.01);
  // Every roadmap edge at a corner node of the block is taut there: none runs into the block
  // diagonally from its corner (the reduced visibility graph).
  const std::vector<Point2D> nodes = planner.roadmapNodes();
  for (const auto& [a, b] : planner.roadmapEdges())
  {
    for (const auto& [corner, other] :
         {std::make_pair(nodes[a], nodes[b]), std::make_pair(nodes[b], nodes[a])})
    {
      for (const Point2D& block_corner :
           {Point2D{15.0, 15.0}, Point2D{25.0, 15.0}, Point2D{15.0, 25.0}, Point2D{25.0, 25.0}})
      {
        if (std::hypot(corner.x - block_corner.x, corner.y - block_corner.y) > 0.01)
          continue;
        // Bisector away from the block: from the block's centre (20, 20) to the corner.
        const double dx = block_corner.x - 20.0, dy = block_corner.y - 20.0;
        EXPECT_LE((other.x - corner.x) * (other.y - corner.y) * dx * dy, 0.0)
            << "edge (" << corner.x << ", " << corner.y << ") - (" << other.x << ", " << other.y
            << ")";
      }
    }
  }
}

TEST(PrmPlanner, TheRoadmapIsReusedAcrossQueries)
{
  PrmPlanner planner(twoRooms(true), kRobot, testParams());
  planner.buildRoadmap();
  const std::vector<Point2D> before = planner.roadmapNodes();
  ASSERT_EQ(before.size(), 300u + planner.cornerNodeCount());
  EXPECT_EQ(planner.cornerNodeCount(), 4u);  // the door's four convex corners
  ASSERT_TRUE(planner.plan({1.0, 1.0, 0.0}, {9.0, 1.0, 0.0}).success);
  ASSERT_TRUE(planner.plan({8.0, 1.0, 0.0}, {2.0, 1.5, 0.0}).success);
  const std::vector<Point2D> after = planner.roadmapNodes();
  ASSERT_EQ(after.size(), before.size());  // start and goal are not kept
  for (std::size_t i = 0; i < before.size(); ++i)
  {
    EXPECT_NEAR(after[i].x, before[i].x, kExact);
    EXPECT_NEAR(after[i].y, before[i].y, kExact);
  }
}

TEST(PrmPlanner, TheSeedMakesPlansReproducible)
{
  const Pose2D start{1.0, 1.0, 0.0}, goal{9.0, 1.0, 0.0};
  PrmParams params = testParams();
  params.simplify_path = false;
  PrmPlanner first(twoRooms(true), kRobot, params);
  PrmPlanner second(twoRooms(true), kRobot, params);
  const PlanResult a = first.plan(start, goal);
  const PlanResult b = second.plan(start, goal);
  ASSERT_TRUE(a.success && b.success);
  ASSERT_EQ(a.waypoints.size(), b.waypoints.size());
  for (std::size_t i = 0; i < a.waypoints.size(); ++i)
  {
    EXPECT_NEAR(a.waypoints[i].x, b.waypoints[i].x, kExact);
    EXPECT_NEAR(a.waypoints[i].y, b.waypoints[i].y, kExact);
  }
}

TEST(PrmPlanner, SimplifyingShortensTheRoadmapPath)
{
  PrmParams params = testParams();
  params.simplify_path = false;
  PrmPlanner raw(twoRooms(true), kRobot, params);
  params.simplify_path = true;
  PrmPlanner simplified(twoRooms(true), kRobot, params);
  const PlanResult a = raw.plan({1.0, 1.0, 0.0}, {9.0, 1.0, 0.0});
  const PlanResult b = simplified.plan({1.0, 1.0, 0.0}, {9.0, 1.0, 0.0});
  ASSERT_TRUE(a.success && b.success);
  EXPECT_LT(b.length, a.length);
  EXPECT_LE(b.waypoints.size(), a.waypoints.size());
  expectCollisionFree(twoRooms(true), 0.2, b);
}

TEST(PrmPlanner, BadEndpointsFailWithTheReason)
{
  PrmPlanner planner(twoRooms(true), kRobot, testParams());
  const auto reason = [&](const Pose2D& start, const Pose2D& goal)
  {
    const PlanResult result = planner.plan(start, goal);
    EXPECT_FALSE(result.success);
    EXPECT_TRUE(result.waypoints.empty());
    return result.failure_reason;
  };
  EXPECT_NE(reason({1, 1, 0}, {12, 1, 0}).find("goal (12.000, 1.000) is off the map"),
            std::string::npos);
  EXPECT_NE(reason({1, 1, 0}, {5.0, 1.0, 0}).find("goal (5.000, 1.000) is in an obstacle"),
            std::string::npos);
  EXPECT_NE(reason({5.0, 1.0, 0}, {1, 1, 0}).find("start (5.000, 1.000) is in an obstacle"),
            std::string::npos);
  EXPECT_NE(reason({-1, 1, 0}, {1, 1, 0}).find("start (-1.000, 1.000) is off the map"),
            std::string::npos);
  EXPECT_NE(reason({1, 1, 0}, {4.8, 1.0, 0}).find("within the inflation"), std::string::npos);
  EXPECT_NE(reason({1, 1, 0}, {NAN, 1.0, 0}).find("off the map"), std::string::npos);
}

TEST(PrmPlanner, AStartNearAWallLeavesTheZoneTheShortestWay)
{
  // The wall's cells end at x = 5.1; points more than 0.2 m from it (x > 5.3) are admissible.
  PrmPlanner planner(twoRooms(true), kRobot, testParams());
  const Pose2D start{5.22, 1.03, 0.0};
  const PlanResult result = planner.plan(start, {8.0, 4.0, 0.0});
  ASSERT_TRUE(result.success) << result.failure_reason;
  EXPECT_TRUE(result.left_inflated_zone);
  ASSERT_GE(result.waypoints.size(), 3u);
  const Pose2D& exit = result.waypoints[1];
  EXPECT_GT(exit.x, 5.3);
  EXPECT_LT(exit.x, 5.3 + 0.003);  // the search's radial step: 0.02 cells
  EXPECT_NEAR(exit.y, start.y, 1e-9);
  EXPECT_TRUE(planner.isAdmissible({exit.x, exit.y}));
}

TEST(PrmPlanner, GoalToleranceReplacesAGoalInTheInflationAsMoveBase)
{
  PrmPlanner planner(twoRooms(true), kRobot, testParams());
  const Pose2D goal{4.8, 1.0, 0.5};  // 0.1 m from the wall
  const PlanResult refused = planner.plan({1.0, 1.0, 0.0}, goal, 0.0);
  EXPECT_FALSE(refused.success);
  EXPECT_NE(refused.failure_reason.find("within the inflation"), std::string::npos);
  const PlanResult too_far = planner.plan({1.0, 1.0, 0.0}, goal, 0.05);
  EXPECT_FALSE(too_far.success);
  EXPECT_NE(too_far.failure_reason.find("within the tolerance"), std::string::npos)
      << too_far.failure_reason;
  const PlanResult replaced = planner.plan({1.0, 1.0, 0.0}, goal, 0.3);
  ASSERT_TRUE(replaced.success) << replaced.failure_reason;
  EXPECT_TRUE(replaced.goal_replaced);
  const Pose2D& end = replaced.waypoints.back();
  EXPECT_NEAR(end.x, 4.7, 0.003);  // the nearest admissible point: 0.2 m from the wall
  EXPECT_NEAR(end.y, 1.0, 1e-9);
  EXPECT_NEAR(end.theta, goal.theta, 1e-12);
  EXPECT_TRUE(planner.isAdmissible({end.x, end.y}));
  // An admissible goal is kept as it is.
  const PlanResult kept = planner.plan({1.0, 1.0, 0.0}, {4.68, 1.0, 0.0}, 0.3);
  ASSERT_TRUE(kept.success);
  EXPECT_FALSE(kept.goal_replaced);
  EXPECT_NEAR(kept.waypoints.back().x, 4.68, 1e-12);
}

TEST(PrmPlanner, ClearanceIsExactNotWholeCells)
{
  // With whole-cell inflation (cover_cells) a goal 0.22 m from the wall is refused; with the
  // exact clearance it is admissible, and 0.19 m is not.
  PrmPlanner planner(twoRooms(true), kRobot, testParams());
  EXPECT_TRUE(planner.plan({1.0, 1.0, 0.0}, {4.68, 1.0, 0.0}).success);
  EXPECT_FALSE(planner.plan({1.0, 1.0, 0.0}, {4.71, 1.0, 0.0}).success);
  EXPECT_NEAR(planner.clearance({4.68, 1.0}), 0.22, 1e-9);
  InflationParams covered = kRobot;
  covered.cover_cells = true;
  PrmPlanner conservative(twoRooms(true), covered, testParams());
  EXPECT_FALSE(conservative.plan({1.0, 1.0, 0.0}, {4.68, 1.0, 0.0}).success);
}

TEST(PrmPlanner, WorksOnAMapWithARotatedOrigin)
{
  // The same two rooms turned by 90 degrees: grid x points along map +y.
  const Pose2D origin{3.0, -1.0, M_PI / 2.0};
  const OccupancyGrid map = twoRooms(true, origin);
  PrmPlanner planner(map, kRobot, testParams());
  // Grid point (gx, gy) [m] is at map (3 - gy, -1 + gx).
  const Pose2D start{3.0 - 1.0, -1.0 + 1.0, 0.0};
  const Pose2D goal{3.0 - 1.0, -1.0 + 9.0, 0.0};
  const PlanResult result = planner.plan(start, goal);
  ASSERT_TRUE(result.success) << result.failure_reason;
  EXPECT_GE(result.waypoints.size(), 3u);
  expectCollisionFree(map, 0.2, result);
}

TEST(PrmPlanner, ConnectionRadiusBoundsEveryEdge)
{
  constexpr double kRadius = 1.0;          // [m]
  for (const int max_neighbors : {0, 12})  // radius alone, and radius with k nearest
  {
    PrmParams params = testParams();
    params.max_neighbors = max_neighbors;
    params.connection_radius = kRadius;
    const OccupancyGrid map = twoRooms(true);
    PrmPlanner planner(map, kRobot, params);
    const PlanResult result = planner.plan({1.0, 1.0, 0.0}, {9.0, 1.0, 0.0});
    ASSERT_TRUE(result.success) << result.failure_reason;
    const std::vector<Point2D> nodes = planner.roadmapNodes();
    const auto edges = planner.roadmapEdges();
    ASSERT_FALSE(edges.empty());
    for (const auto& [a, b] : edges)
      EXPECT_LE(std::hypot(nodes[a].x - nodes[b].x, nodes[a].y - nodes[b].y), kRadius + kExact);
    expectCollisionFree(map, 0.2, result);
  }
}

TEST(PrmPlanner, IsSegmentFreeMatchesTheInflatedMap)
{
  PrmPlanner planner(twoRooms(true), kRobot, testParams());
  EXPECT_TRUE(planner.isSegmentFree({1.0, 1.0}, {4.0, 5.0}));
  EXPECT_FALSE(planner.isSegmentFree({1.0, 1.0}, {9.0, 1.0}));  // through the wall
  EXPECT_TRUE(planner.isSegmentFree({3.0, 3.0}, {7.0, 3.0}));   // through the door
  EXPECT_FALSE(planner.isSegmentFree({3.0, 3.5}, {7.0, 3.5}));  // the door's inflated edge
  // Exact: the door's edges are at y = 2.5 and 3.5, so the free band is y in (2.7, 3.3).
  EXPECT_TRUE(planner.isSegmentFree({3.0, 3.29}, {7.0, 3.29}));
  EXPECT_FALSE(planner.isSegmentFree({3.0, 3.31}, {7.0, 3.31}));
  EXPECT_TRUE(planner.isSegmentFree({3.0, 2.71}, {7.0, 2.71}));
  EXPECT_FALSE(planner.isSegmentFree({3.0, 2.69}, {7.0, 2.69}));
}

TEST(PrmPlanner, AMapWithoutFreeSpaceSaysSo)
{
  const std::string reason = "the map has no free cell once inflated";
  const auto failure = [](const OccupancyGrid& map, const InflationParams& inflation)
  {
    PrmPlanner planner(map, inflation, testParams());
    const PlanResult result = planner.plan({0.5, 0.5, 0}, {1.5, 1.5, 0});
    EXPECT_FALSE(result.success);
    return result.failure_reason;
  };
  // 1 x 1 free cell: inflated away by the map's border.
  EXPECT_NE(failure(OccupancyGrid(1, 1, 0.1, Pose2D{}, kFreeCell), kRobot).find("(1 x 1 cells;"),
            std::string::npos);
  const OccupancyGrid unknown(40, 40, 0.1, Pose2D{}, kUnknownCell);
  EXPECT_NE(failure(unknown, kRobot).find(reason), std::string::npos);
  EXPECT_NE(failure(OccupancyGrid(40, 40, 0.1, Pose2D{}, kOccupiedCell), kRobot).find(reason),
            std::string::npos);
  // The same unknown map with allow_unknown has free space: a plan, not that reason.
  InflationParams allow_unknown = kRobot;
  allow_unknown.allow_unknown = true;
  PrmPlanner planner(unknown, allow_unknown, testParams());
  const PlanResult result = planner.plan({1.0, 1.0, 0}, {3.0, 3.0, 0});
  EXPECT_TRUE(result.success) << result.failure_reason;
}

TEST(PrmParams, RejectsBadValues)
{
  EXPECT_NO_THROW(PrmParams().validate());
  const auto message = [](const PrmParams& params)
  { return invalidArgumentMessage([&params] { params.validate(); }); };
  PrmParams params;
  params.num_samples = 0;
  EXPECT_NE(message(params).find("num_samples"), std::string::npos);
  params = PrmParams();
  params.max_samples = params.num_samples - 1;
  EXPECT_NE(message(params).find("max_samples"), std::string::npos);
  params = PrmParams();
  params.max_neighbors = -1;
  EXPECT_NE(message(params).find("max_neighbors"), std::string::npos);
  params = PrmParams();
  params.connection_radius = -1.0;
  EXPECT_NE(message(params).find("connection_radius"), std::string::npos);
  params = PrmParams();
  params.max_neighbors = 0;
  params.connection_radius = 0.0;
  EXPECT_NE(message(params).find("at least one"), std::string::npos);
  params = PrmParams();
  params.max_simplify_rounds = -1;
  EXPECT_NE(message(params).find("max_simplify_rounds"), std::string::npos);
}

}  // namespace
}  // namespace diff_drive_nav
