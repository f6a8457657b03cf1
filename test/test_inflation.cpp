// The exact Euclidean distance transform against brute force, and the inflated grid's shape.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "diff_drive_nav/core/footprint.h"
#include "diff_drive_nav/core/inflation.h"

namespace diff_drive_nav
{
namespace
{
/// Squared distances are sums of squared integers: exact in double.
constexpr double kExact = 1e-9;

TEST(DistanceTransform, MatchesBruteForceOnRandomGrids)
{
  std::mt19937 rng(7);
  for (const double density : {0.002, 0.05, 0.3})
  {
    const int width = 37, height = 23;
    std::bernoulli_distribution is_seed(density);
    std::vector<bool> seeds(width * height);
    for (std::size_t i = 0; i < seeds.size(); ++i)
      seeds[i] = is_seed(rng);
    seeds[5] = true;  // at least one seed
    const std::vector<double> distance = squaredDistanceTransform(seeds, width, height);
    for (int row = 0; row < height; ++row)
    {
      for (int col = 0; col < width; ++col)
      {
        double nearest = std::numeric_limits<double>::infinity();
        for (int i = 0; i < width * height; ++i)
          if (seeds[i])
            nearest =
                std::min(nearest, std::pow(i % width - col, 2) + std::pow(i / width - row, 2));
        EXPECT_NEAR(distance[row * width + col], nearest, kExact)
            << "cell (" << col << ", " << row << ") density " << density;
      }
    }
  }
}

TEST(DistanceTransform, NoSeedIsInfinitelyFar)
{
  const std::vector<double> distance = squaredDistanceTransform(std::vector<bool>(6, false), 3, 2);
  for (double d : distance)
    EXPECT_TRUE(std::isinf(d));
  EXPECT_THROW(squaredDistanceTransform(std::vector<bool>(5, false), 3, 2), std::invalid_argument);
}

int countValue(const OccupancyGrid& grid, std::int8_t value)
{
  return static_cast<int>(std::count(grid.data().begin(), grid.data().end(), value));
}

TEST(Inflation, OneObstacleGrowsIntoADisc)
{
  // Radius 4 cells: the lattice points with i^2 + j^2 <= 16 are 49 (a square would be 81).
  OccupancyGrid map(41, 41, 0.05, {0.0, 0.0, 0.0});
  map.set({20, 20}, kOccupiedCell);
  const OccupancyGrid inflated = inflate(map, {0.20, false, 65, 0.0, false});
  EXPECT_EQ(countValue(inflated, kOccupiedCell), 1);
  int zone_near_obstacle = 0;  // the map border's own zone is further out
  for (int row = 14; row <= 26; ++row)
    for (int col = 14; col <= 26; ++col)
      zone_near_obstacle += inflated.at({col, row}) == kInflatedCell;
  EXPECT_EQ(zone_near_obstacle, 48);
  EXPECT_EQ(inflated.at({24, 20}), kInflatedCell);  // exactly the radius away: inside
  EXPECT_EQ(inflated.at({25, 20}), kFreeCell);
  EXPECT_EQ(inflated.at({23, 23}), kFreeCell);      // sqrt(18) > 4: the square's corner is free
  EXPECT_EQ(inflated.at({23, 22}), kInflatedCell);  // sqrt(13) < 4
}

TEST(Inflation, ZoneMatchesBruteForceOnARandomMap)
{
  // Each cell: 100 on an obstacle, 99 when some obstacle centre (or the virtual border ring) is
  // within the radius of its centre, 0 otherwise.
  std::mt19937 rng(11);
  std::bernoulli_distribution is_obstacle(0.04);
  const int width = 31, height = 27;
  const double resolution = 0.05, radius = 0.17;  // 3.4 cells: not a whole number of cells
  OccupancyGrid map(width, height, resolution, {0.0, 0.0, 0.0});
  for (int row = 0; row < height; ++row)
    for (int col = 0; col < width; ++col)
      if (is_obstacle(rng))
        map.set({col, row}, kOccupiedCell);
  const OccupancyGrid inflated = inflate(map, {radius, false, 65, 0.0, false});
  for (int row = 0; row < height; ++row)
  {
    for (int col = 0; col < width; ++col)
    {
      double nearest = std::numeric_limits<double>::infinity();
      for (int r = -1; r <= height; ++r)
        for (int c = -1; c <= width; ++c)
        {
          const bool outside = r < 0 || c < 0 || r >= height || c >= width;
          if (outside || map.at({c, r}) == kOccupiedCell)
            nearest = std::min(nearest, resolution * std::hypot(c - col, r - row));
        }
      const std::int8_t expected =
          nearest == 0.0 ? kOccupiedCell : (nearest <= radius ? kInflatedCell : kFreeCell);
      EXPECT_EQ(inflated.at({col, row}), expected) << "cell (" << col << ", " << row << ")";
    }
  }
}

TEST(Inflation, TheMapBorderIsAWall)
{
  // Radius 2 cells: the virtual wall just outside the map reaches two cells in.
  const OccupancyGrid map(20, 20, 1.0, {0.0, 0.0, 0.0});
  const OccupancyGrid inflated = inflate(map, {2.0, false, 65, 0.0, false});
  EXPECT_EQ(inflated.at({0, 10}), kInflatedCell);
  EXPECT_EQ(inflated.at({1, 10}), kInflatedCell);
  EXPECT_EQ(inflated.at({2, 10}), kFreeCell);
  EXPECT_EQ(inflated.at({19, 10}), kInflatedCell);
  EXPECT_EQ(inflated.at({17, 10}), kFreeCell);
  EXPECT_EQ(inflated.at({10, 18}), kInflatedCell);
}

TEST(Inflation, ZeroRadiusKeepsOnlyTheObstacles)
{
  OccupancyGrid map(5, 5, 0.1, {0.0, 0.0, 0.0});
  map.set({0, 0}, kOccupiedCell);
  map.set({2, 2}, 70);  // above the default threshold 65
  map.set({3, 3}, 50);  // below it: free
  const OccupancyGrid inflated = inflate(map, {0.0, false, 65, 0.0, false});
  EXPECT_EQ(inflated.at({0, 0}), kOccupiedCell);
  EXPECT_EQ(inflated.at({2, 2}), kOccupiedCell);
  EXPECT_EQ(inflated.at({3, 3}), kFreeCell);
  EXPECT_EQ(countValue(inflated, kInflatedCell), 0);
}

TEST(Inflation, UnknownCellsAreObstaclesUnlessAllowed)
{
  OccupancyGrid map(9, 9, 0.1, {0.0, 0.0, 0.0});
  map.set({4, 4}, kUnknownCell);
  const OccupancyGrid strict = inflate(map, {0.1, false, 65, 0.0, false});
  EXPECT_EQ(strict.at({4, 4}), kOccupiedCell);
  EXPECT_EQ(strict.at({5, 4}), kInflatedCell);
  const OccupancyGrid lenient = inflate(map, {0.1, true, 65, 0.0, false});
  EXPECT_EQ(lenient.at({4, 4}), kFreeCell);
  EXPECT_EQ(lenient.at({5, 4}), kFreeCell);
}

TEST(Inflation, KeepsTheGeometryOfTheMap)
{
  const OccupancyGrid map(7, 3, 0.25, {1.0, -2.0, 0.5});
  const OccupancyGrid inflated = inflate(map, {0.0, false, 65, 0.0, false});
  EXPECT_EQ(inflated.width(), 7);
  EXPECT_EQ(inflated.height(), 3);
  EXPECT_NEAR(inflated.resolution(), 0.25, kExact);
  EXPECT_NEAR(inflated.origin().theta, 0.5, kExact);
}

/// A map with random obstacle cells (fixed seed), for the clearance tests.
OccupancyGrid randomObstacleMap(unsigned seed)
{
  OccupancyGrid map(40, 30, 0.05, {0.3, -0.2, 0.0});
  std::mt19937 generator(seed);
  std::bernoulli_distribution is_obstacle(0.02);
  for (int row = 0; row < map.height(); ++row)
    for (int col = 0; col < map.width(); ++col)
      if (is_obstacle(generator))
        map.set({col, row}, kOccupiedCell);
  return map;
}

/// How many of the sampled points in free inflated cells have an obstacle cell's area closer
/// than robot_radius + safety_margin (what the simulator counts as a collision).
int pointsInFreeCellsTooCloseToObstacles(const OccupancyGrid& map, const InflationParams& params)
{
  const OccupancyGrid inflated = inflate(map, params);
  std::mt19937 generator(3);
  std::uniform_real_distribution<double> offset(-0.5, 0.5);
  int too_close = 0;
  for (int row = 0; row < map.height(); ++row)
    for (int col = 0; col < map.width(); ++col)
    {
      if (inflated.at({col, row}) != kFreeCell)
        continue;
      double cx = 0.0, cy = 0.0;
      map.cellCenter({col, row}, cx, cy);
      for (int sample = 0; sample < 20; ++sample)
      {
        const double x = cx + offset(generator) * map.resolution();
        const double y = cy + offset(generator) * map.resolution();
        // A hair less than the clearance: points exactly on it do not count.
        if (discHitsObstacle(map, x, y, params.robot_radius + params.safety_margin - 1e-9, 65))
          ++too_close;
      }
    }
  return too_close;
}

TEST(Inflation, CoveringCellsGuaranteesTheClearanceAnywhereInAFreeCell)
{
  InflationParams params;  // robot_radius 0.2, safety_margin 0.03, cover_cells
  for (unsigned seed = 1; seed <= 3; ++seed)
    EXPECT_EQ(pointsInFreeCellsTooCloseToObstacles(randomObstacleMap(seed), params), 0)
        << "seed " << seed;
}

TEST(Inflation, PlainCentreToCentreInflationDoesNotGuaranteeIt)
{
  // The reason for cover_cells: without it, points of free cells come closer than the radius.
  InflationParams params;
  params.cover_cells = false;
  EXPECT_GT(pointsInFreeCellsTooCloseToObstacles(randomObstacleMap(1), params), 0);
}

TEST(InflationParams, InflationRadiusAddsMarginAndCellDiagonal)
{
  InflationParams params;
  params.robot_radius = 0.2;
  params.safety_margin = 0.03;
  EXPECT_NEAR(params.inflationRadius(0.05), 0.23 + 0.05 * std::sqrt(2.0), 1e-12);
  params.cover_cells = false;
  EXPECT_NEAR(params.inflationRadius(0.05), 0.23, 1e-12);
}

TEST(InflationParams, RejectsBadValues)
{
  InflationParams params;
  EXPECT_NO_THROW(params.validate());
  params.robot_radius = -0.1;
  try
  {
    params.validate();
    ADD_FAILURE() << "negative robot_radius accepted";
  }
  catch (const std::invalid_argument& error)
  {
    EXPECT_NE(std::string(error.what()).find("robot_radius"), std::string::npos);
  }
  params = InflationParams();
  params.safety_margin = -0.01;
  EXPECT_THROW(params.validate(), std::invalid_argument);
  params = InflationParams();
  params.occupied_threshold = 0;
  EXPECT_THROW(params.validate(), std::invalid_argument);
  params.occupied_threshold = 101;
  EXPECT_THROW(params.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace diff_drive_nav
