// Unit tests of core/exploration.h: the path check against a map update, the grid
// grown to contain a goal, frontiers, reachable distances and the frontier choice.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <stdexcept>

#include "diff_drive_nav/core/corner_check.h"
#include "diff_drive_nav/core/exploration.h"
#include "diff_drive_nav/core/inflation.h"

using namespace diff_drive_nav;

namespace
{
constexpr double kResolution = 0.1;

/// 40 x 20 cells of 0.1 m (4 m x 2 m), origin (0, 0), every cell fill.
OccupancyGrid grid(std::int8_t fill = kFreeCell)
{
  return OccupancyGrid(40, 20, kResolution, Pose2D{0.0, 0.0, 0.0}, fill);
}

/// A wall of occupied cells across the grid at column col.
void wallAtColumn(OccupancyGrid& g, int col, std::int8_t value = kOccupiedCell)
{
  for (int row = 0; row < g.height(); ++row)
    g.set({col, row}, value);
}

const std::vector<Eigen::Vector2d> kStraight = {{0.25, 1.0}, {2.0, 1.0}, {3.75, 1.0}};
}  // namespace

TEST(PathBlockage, FreePathIsNotBlocked)
{
  EXPECT_FALSE(findPathBlockage(kStraight, {0.25, 1.0}, grid()).blocked);
}

TEST(PathBlockage, WallAheadIsFoundAtItsFace)
{
  OccupancyGrid g = grid();
  wallAtColumn(g, 30);  // x in [3.0, 3.1)
  const PathBlockage b = findPathBlockage(kStraight, {0.25, 1.0}, g);
  ASSERT_TRUE(b.blocked);
  EXPECT_EQ(b.segment, 1u);
  // The first sample in the wall: within half a cell (the sampling step) of its face.
  EXPECT_GE(b.point.x(), 3.0);
  EXPECT_LT(b.point.x(), 3.0 + 0.5 * kResolution + 1e-9);
  EXPECT_NEAR(b.point.y(), 1.0, 1e-9);
}

TEST(PathBlockage, WallBehindTheRobotIsDrivenAlready)
{
  OccupancyGrid g = grid();
  wallAtColumn(g, 10);  // x in [1.0, 1.1): passed by a robot at x = 2.5
  EXPECT_FALSE(findPathBlockage(kStraight, {2.5, 1.02}, g).blocked);
  EXPECT_TRUE(findPathBlockage(kStraight, {0.5, 1.02}, g).blocked);
}

TEST(PathBlockage, UnknownAndOffGridCountAsBlocked)
{
  OccupancyGrid g = grid();
  wallAtColumn(g, 20, kUnknownCell);
  EXPECT_TRUE(findPathBlockage(kStraight, {0.25, 1.0}, g).blocked);
  const std::vector<Eigen::Vector2d> off = {{1.0, 1.0}, {5.0, 1.0}};
  const PathBlockage b = findPathBlockage(off, {1.0, 1.0}, grid());
  ASSERT_TRUE(b.blocked);
  EXPECT_GE(b.point.x(), 4.0);
}

TEST(PathBlockage, StartInTheInflationIsLeftWithoutAReport)
{
  // The robot stands in cells not free (a wall seen next to it): the path that leaves them is
  // the planner's start case, not a blockage; a wall further on still is one.
  OccupancyGrid g = grid();
  for (int col = 0; col < 5; ++col)
    wallAtColumn(g, col, 99);  // x < 0.5: inflated
  EXPECT_FALSE(findPathBlockage(kStraight, {0.25, 1.0}, g).blocked);
  wallAtColumn(g, 30);
  const PathBlockage b = findPathBlockage(kStraight, {0.25, 1.0}, g);
  ASSERT_TRUE(b.blocked);
  EXPECT_GE(b.point.x(), 3.0);
}

TEST(PathBlockage, FewerThanTwoPointsNeverBlock)
{
  OccupancyGrid g = grid(kOccupiedCell);
  EXPECT_FALSE(findPathBlockage({}, {1.0, 1.0}, g).blocked);
  EXPECT_FALSE(findPathBlockage({{1.0, 1.0}}, {1.0, 1.0}, g).blocked);
}

TEST(ExtendToContain, PointsInsideLeaveTheGrid)
{
  OccupancyGrid g = grid();
  g.set({3, 4}, kOccupiedCell);
  const OccupancyGrid same = extendToContain(g, {{1.0, 1.0}, {3.0, 1.5}}, 0.3);
  EXPECT_EQ(same.width(), g.width());
  EXPECT_EQ(same.height(), g.height());
  EXPECT_EQ(same.data(), g.data());
}

TEST(ExtendToContain, GrowsWithUnknownAndKeepsCellsInPlace)
{
  OccupancyGrid g = grid();
  g.set({3, 4}, kOccupiedCell);
  const OccupancyGrid grown = extendToContain(g, {{-1.0, 1.0}, {6.0, 3.0}}, 0.5);
  // x from -1.5 to 6.5, y from 0 to 3.5 (the margin), whole cells.
  EXPECT_NEAR(grown.origin().x, -1.5, 1e-9);
  EXPECT_NEAR(grown.origin().y, 0.0, 1e-9);
  EXPECT_EQ(grown.width(), 80);
  EXPECT_EQ(grown.height(), 35);
  // The occupied cell keeps its world position; the new cells are unknown; old free stays free.
  CellIndex cell;
  ASSERT_TRUE(grown.worldToCell(0.35, 0.45, cell));
  EXPECT_EQ(grown.at(cell), kOccupiedCell);
  ASSERT_TRUE(grown.worldToCell(1.05, 1.05, cell));
  EXPECT_EQ(grown.at(cell), kFreeCell);
  ASSERT_TRUE(grown.worldToCell(-1.0, 1.0, cell));
  EXPECT_EQ(grown.at(cell), kUnknownCell);
  ASSERT_TRUE(grown.worldToCell(6.0, 3.0, cell));
  EXPECT_EQ(grown.at(cell), kUnknownCell);
  ASSERT_TRUE(grown.worldToCell(1.0, 2.5, cell));
  EXPECT_EQ(grown.at(cell), kUnknownCell);
}

TEST(ExtendToContain, BadInputIsRefusedByName)
{
  try
  {
    extendToContain(grid(), {{NAN, 1.0}}, 0.1);
    FAIL() << "a NaN point was accepted";
  }
  catch (const std::invalid_argument& e)
  {
    EXPECT_NE(std::string(e.what()).find("not finite"), std::string::npos) << e.what();
  }
  EXPECT_THROW(extendToContain(grid(), {{1.0, 1.0}}, -0.1), std::invalid_argument);
  EXPECT_THROW(extendToContain(grid(), {{1e6, 1.0}}, 0.1, 1000000), std::invalid_argument);
  OccupancyGrid rotated(10, 10, 0.1, Pose2D{0.0, 0.0, 0.3});
  EXPECT_THROW(extendToContain(rotated, {{5.0, 1.0}}, 0.1), std::invalid_argument);
}

TEST(Frontiers, KnownFreeNextToUnknownAreGroupedLargestFirst)
{
  // Left half known free, right half unknown: one frontier along column 19 (20 cells); a small
  // unknown pocket of 2 x 2 cells in the free half: a frontier of the 8 cells around it... at
  // min_frontier_size 9 it is ignored.
  OccupancyGrid g = grid(kUnknownCell);
  for (int row = 0; row < 20; ++row)
    for (int col = 0; col < 20; ++col)
      g.set({col, row}, kFreeCell);
  for (int row = 8; row < 10; ++row)
    for (int col = 5; col < 7; ++col)
      g.set({col, row}, kUnknownCell);
  FrontierParams params;
  params.min_frontier_size = 1;
  const std::vector<Frontier> all = findFrontiers(g, params);
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[0].cells.size(), 20u);
  EXPECT_NEAR(all[0].centroid.x(), 1.95, 1e-9);
  EXPECT_NEAR(all[0].centroid.y(), 1.0, 1e-9);
  EXPECT_EQ(all[1].cells.size(), 8u);  // 4-neighbours of the pocket: 2 on each side
  EXPECT_NEAR(all[1].centroid.x(), 0.6, 1e-9);
  EXPECT_NEAR(all[1].centroid.y(), 0.9, 1e-9);
  params.min_frontier_size = 9;
  EXPECT_EQ(findFrontiers(g, params).size(), 1u);
}

TEST(Frontiers, WallsAndFullyKnownMapsHaveNone)
{
  // Free cells next to walls only, or unknown cells behind a wall: no frontier.
  OccupancyGrid g = grid(kUnknownCell);
  for (int row = 0; row < 20; ++row)
    for (int col = 0; col < 20; ++col)
      g.set({col, row}, kFreeCell);
  wallAtColumn(g, 20);
  EXPECT_TRUE(findFrontiers(g, FrontierParams()).empty());
  EXPECT_TRUE(findFrontiers(grid(), FrontierParams()).empty());
}

TEST(Frontiers, ParametersAreValidatedByName)
{
  FrontierParams p;
  p.min_frontier_size = 0;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p = FrontierParams();
  p.occupied_threshold = 101;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p = FrontierParams();
  p.blacklist_radius = -1.0;
  try
  {
    p.validate();
    FAIL();
  }
  catch (const std::invalid_argument& e)
  {
    EXPECT_NE(std::string(e.what()).find("blacklist_radius"), std::string::npos);
  }
}

TEST(ReachableDistances, GoesAroundAWallThroughItsDoor)
{
  // A wall at column 20 with a door at rows 15..17: the distance to the far side is the way
  // through the door, not the straight line; a closed pocket is unreachable.
  OccupancyGrid g = grid();
  wallAtColumn(g, 20);
  for (int row = 15; row < 18; ++row)
    g.set({20, row}, kFreeCell);
  const std::vector<double> d = reachableDistances(g, {1.05, 0.55}, 0.3);
  CellIndex target{30, 5};  // (3.05, 0.55)
  const double through_door = d[g.index(target)];
  // Through the door's cell (20, 15), entered and left straight (no corner cutting): 18
  // diagonal and 4 straight steps, 2.95 m, against 2.0 m straight through the wall.
  EXPECT_GT(through_door, 2.9);
  EXPECT_LT(through_door, 3.4);
  EXPECT_NEAR(d[g.index({10, 5})], 0.0, 1e-9);
  EXPECT_NEAR(d[g.index({12, 5})], 0.2, 1e-9);
  EXPECT_LT(d[g.index({20, 5})], 0.0);  // the wall itself
  // Closing the door: the far side is unreachable.
  for (int row = 15; row < 18; ++row)
    g.set({20, row}, kOccupiedCell);
  EXPECT_LT(reachableDistances(g, {1.05, 0.55}, 0.3)[g.index(target)], 0.0);
}

TEST(ReachableDistances, UnknownOfTheKnownMapIsNotCrossedAndInflationIsEscaped)
{
  OccupancyGrid known = grid();
  wallAtColumn(known, 20, kUnknownCell);
  OccupancyGrid inflated = grid();  // allow_unknown: the unknown column reads free
  EXPECT_GT(reachableDistances(inflated, {1.05, 0.55}, 0.3)[inflated.index({30, 5})], 0.0);
  EXPECT_LT(reachableDistances(inflated, {1.05, 0.55}, 0.3, &known)[inflated.index({30, 5})], 0.0);
  // The robot's own cell inflated: the free cells within the escape radius start the search.
  inflated.set({10, 5}, 99);
  const std::vector<double> d = reachableDistances(inflated, {1.05, 0.55}, 0.15);
  EXPECT_NEAR(d[inflated.index({11, 5})], 0.1, 1e-9);
  EXPECT_LT(d[inflated.index({10, 5})], 0.0);
  EXPECT_LT(reachableDistances(inflated, {1.05, 0.55}, 0.05)[inflated.index({11, 5})], 0.0);
  const OccupancyGrid small(3, 3, 0.1, Pose2D{});
  EXPECT_THROW(reachableDistances(inflated, {1.0, 1.0}, 0.1, &small), std::invalid_argument);
}

TEST(ChooseFrontier, NearestReachableNotBlacklisted)
{
  // Frontiers on the left (x = 0.05) and on the right (x = 3.95) of a free grid; the robot at
  // x = 1.05: the left one is nearer. Blacklisted, the right one is chosen; both blacklisted:
  // none.
  OccupancyGrid map = grid(kFreeCell);
  for (int row = 0; row < 20; ++row)
  {
    map.set({0, row}, kUnknownCell);
    map.set({39, row}, kUnknownCell);
  }
  const std::vector<Frontier> frontiers = findFrontiers(map, FrontierParams());
  ASSERT_EQ(frontiers.size(), 2u);
  OccupancyGrid inflated = grid(kFreeCell);
  const std::vector<double> d = reachableDistances(inflated, {1.05, 1.05}, 0.3, &map);
  FrontierParams params;
  std::optional<FrontierTarget> t = chooseFrontier(frontiers, inflated, d, {}, params);
  ASSERT_TRUE(t);
  EXPECT_NEAR(t->point.x(), 0.15, 1e-9);
  EXPECT_NEAR(t->point.y(), 1.05, 1e-9);
  EXPECT_NEAR(t->distance, 0.9, 1e-9);
  t = chooseFrontier(frontiers, inflated, d, {{0.15, 1.0}}, params);
  ASSERT_TRUE(t);
  // The left frontier's cells more than 0.5 m from the blacklisted point are still nearer
  // ((0.15, 0.45): 1.15 m) than the right frontier (2.7 m).
  EXPECT_NEAR(t->point.x(), 0.15, 1e-9);
  EXPECT_GT(std::abs(t->point.y() - 1.0), 0.5);
  params.blacklist_radius = 2.0;
  t = chooseFrontier(frontiers, inflated, d, {{0.15, 1.0}}, params);
  ASSERT_TRUE(t);
  EXPECT_NEAR(t->point.x(), 3.85, 1e-9);
  EXPECT_FALSE(chooseFrontier(frontiers, inflated, d, {{0.15, 1.0}, {3.85, 1.0}}, params));
  // A frontier cell in the inflation is no target.
  for (int row = 0; row < 20; ++row)
    for (int col = 0; col < 3; ++col)
      inflated.set({col, row}, 99);
  const std::vector<double> d2 = reachableDistances(inflated, {1.05, 1.05}, 0.3, &map);
  t = chooseFrontier(frontiers, inflated, d2, {}, FrontierParams());
  ASSERT_TRUE(t);
  EXPECT_NEAR(t->point.x(), 3.85, 1e-9);
  EXPECT_THROW(chooseFrontier(frontiers, inflated, {1.0}, {}, FrontierParams()),
               std::invalid_argument);
}

TEST(ChooseFrontier, WithAClearMapTheTargetKeepsTheClearanceFromUnknownCells)
{
  // Unknown on the left (x < 0.6) and the right (x > 3.4) of a free grid, the robot at
  // (1.55, 1.05). The frontier cells (x = 0.65, x = 3.35) border the unknown: the target is the
  // reachable cell nearest the robot that is farther than the clearance from every unknown
  // cell's centre (x >= 0.95) and within the approach radius of a frontier cell (x <= 1.1):
  // straight left of the robot, at x = 1.05.
  constexpr double kClearance = 0.3;
  OccupancyGrid map = grid(kFreeCell);
  for (int row = 0; row < 20; ++row)
    for (int col = 0; col < 6; ++col)
    {
      map.set({col, row}, kUnknownCell);
      map.set({39 - col, row}, kUnknownCell);
    }
  const std::vector<Frontier> frontiers = findFrontiers(map, FrontierParams());
  ASSERT_EQ(frontiers.size(), 2u);
  InflationParams inflation;
  inflation.robot_radius = kClearance;
  inflation.safety_margin = 0.0;
  inflation.allow_unknown = true;
  const OccupancyGrid inflated = inflate(map, inflation);
  inflation.allow_unknown = false;
  const OccupancyGrid clear = inflate(map, inflation);
  const std::vector<double> d = reachableDistances(inflated, {1.55, 1.05}, 0.3, &map);
  const double approach = approachRadius(kClearance, kResolution);
  EXPECT_NEAR(approach, 0.45, 1e-12);
  const FrontierParams params;
  std::optional<FrontierTarget> t = chooseFrontier(frontiers, inflated, d, {}, params);
  ASSERT_TRUE(t);
  EXPECT_NEAR(t->point.x(), 0.65, 1e-9);  // without the clear map: the frontier cell itself
  EXPECT_EQ(t->frontier_point, t->point);
  t = chooseFrontier(frontiers, inflated, d, {}, params, &clear, approach);
  ASSERT_TRUE(t);
  EXPECT_EQ(t->frontier, 0u) << "the left frontier (the nearer one)";
  EXPECT_NEAR(t->frontier_point.x(), 0.65, 1e-9);
  EXPECT_NEAR(t->point.x(), 1.05, 1e-9);
  EXPECT_LE((t->point - t->frontier_point).norm(), approach + 1e-9);
  EXPECT_NEAR(t->point.y(), 1.05, 1e-9);
  EXPECT_NEAR(t->distance, 0.5, 1e-9);
  EXPECT_FALSE(isFree(clear, {0.85, 1.05})) << "within the clearance of the unknown cells";
  EXPECT_TRUE(isFree(clear, t->point));
  // The left frontier blacklisted: the right one's target, as far from its unknown cells.
  const std::optional<FrontierTarget> right = chooseFrontier(
      frontiers, inflated, d, {{0.65, 1.05}}, FrontierParams{65, 8, 2.0}, &clear, approach);
  ASSERT_TRUE(right);
  EXPECT_NEAR(right->frontier_point.x(), 3.35, 1e-9);
  EXPECT_NEAR(right->point.x(), 2.95, 1e-9);
  EXPECT_NEAR(right->distance, 1.4, 1e-9);
  // No clear cell within the approach radius of a frontier: no target (an approach of 0 finds
  // none, since every frontier cell borders an unknown one).
  EXPECT_FALSE(chooseFrontier(frontiers, inflated, d, {}, params, &clear, 0.0));
  EXPECT_THROW(chooseFrontier(frontiers, inflated, d, {}, params, &clear, -0.1),
               std::invalid_argument);
  const OccupancyGrid small(3, 3, 0.1, Pose2D{});
  EXPECT_THROW(chooseFrontier(frontiers, inflated, d, {}, params, &small, approach),
               std::invalid_argument);
  EXPECT_THROW(approachRadius(0.3, 0.0), std::invalid_argument);
}

TEST(ChooseFrontier, FrontierNearTellsWhetherATargetIsStillOpen)
{
  OccupancyGrid map = grid(kFreeCell);
  for (int row = 0; row < 20; ++row)
    map.set({0, row}, kUnknownCell);
  const std::vector<Frontier> frontiers = findFrontiers(map, FrontierParams());
  EXPECT_TRUE(frontierNear(frontiers, map, {0.2, 1.0}, 0.1));
  EXPECT_FALSE(frontierNear(frontiers, map, {0.5, 1.0}, 0.3));
}

TEST(ExplorerParams, YamlHoldsTheStructDefaults)
{
  const ExplorerParams defaults;
  const YAML::Node yaml = YAML::LoadFile(std::string(PACKAGE_SOURCE_DIR) + "/config/explorer.yaml");
  EXPECT_EQ(yaml.size(), 15u) << "config/explorer.yaml: keys differ from the struct's";
  EXPECT_EQ(yaml["occupied_threshold"].as<int>(), defaults.frontier.occupied_threshold);
  EXPECT_EQ(yaml["min_frontier_size"].as<int>(), defaults.frontier.min_frontier_size);
  EXPECT_DOUBLE_EQ(yaml["blacklist_radius"].as<double>(), defaults.frontier.blacklist_radius);
  EXPECT_EQ(yaml["global_frame"].as<std::string>(), defaults.global_frame);
  EXPECT_EQ(yaml["robot_frame"].as<std::string>(), defaults.robot_frame);
  EXPECT_DOUBLE_EQ(yaml["target_clearance"].as<double>(), defaults.target_clearance);
  EXPECT_DOUBLE_EQ(yaml["escape_radius"].as<double>(), defaults.escape_radius);
  EXPECT_DOUBLE_EQ(yaml["target_reach"].as<double>(), defaults.target_reach);
  EXPECT_DOUBLE_EQ(yaml["goal_timeout"].as<double>(), defaults.goal_timeout);
  EXPECT_DOUBLE_EQ(yaml["update_period"].as<double>(), defaults.update_period);
  EXPECT_EQ(yaml["return_to_start"].as<bool>(), defaults.return_to_start);
  EXPECT_EQ(yaml["save_map"].as<bool>(), defaults.save_map);
  EXPECT_EQ(yaml["save_map_service"].as<std::string>(), defaults.save_map_service);
  EXPECT_EQ(yaml["map_file"].as<std::string>(), defaults.map_file);
  EXPECT_EQ(yaml["inflated_map_topic"].as<std::string>(), defaults.inflated_map_topic);
  EXPECT_NO_THROW(defaults.validate());
}

TEST(ExplorerParams, ValidateNamesTheBrokenParameter)
{
  const auto expectNamed = [](const ExplorerParams& p, const std::string& name)
  {
    try
    {
      p.validate();
      ADD_FAILURE() << name << ": accepted";
    }
    catch (const std::invalid_argument& e)
    {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  };
  ExplorerParams p;
  p.target_clearance = 0.0;
  expectNamed(p, "target_clearance");
  p = ExplorerParams();
  p.escape_radius = -0.1;
  expectNamed(p, "escape_radius");
  p = ExplorerParams();
  p.target_reach = 0.0;
  expectNamed(p, "target_reach");
  p = ExplorerParams();
  p.goal_timeout = -1.0;
  expectNamed(p, "goal_timeout");
  p = ExplorerParams();
  p.update_period = 0.0;
  expectNamed(p, "update_period");
  p = ExplorerParams();
  p.inflated_map_topic = "";
  expectNamed(p, "inflated_map_topic");
  p = ExplorerParams();
  p.global_frame = "";
  expectNamed(p, "global_frame");
  p = ExplorerParams();
  p.save_map_service = "";
  expectNamed(p, "save_map_service");
  p.save_map = false;
  EXPECT_NO_THROW(p.validate());
  p = ExplorerParams();
  p.frontier.min_frontier_size = 0;
  expectNamed(p, "min_frontier_size");
}
