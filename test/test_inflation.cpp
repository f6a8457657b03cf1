// The exact Euclidean distance transform against brute force, the inflated grid's shape, and
// the exact clearance field against brute force, the simulator's and the corner check's models.
#include <gtest/gtest.h>

#include "expect_rejected.h"

#include <cmath>
#include <limits>
#include <random>

#include "diff_drive_nav/core/corner_check.h"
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
  InflationParams params;  // robot_radius 0.2, safety_margin 0.03
  params.cover_cells = true;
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
  params.cover_cells = true;
  EXPECT_NEAR(params.inflationRadius(0.05), 0.23 + 0.05 * std::sqrt(2.0), 1e-12);
  params.cover_cells = false;
  EXPECT_NEAR(params.inflationRadius(0.05), 0.23, 1e-12);
}

TEST(InflationParams, RejectsBadValues)
{
  InflationParams params;
  EXPECT_NO_THROW(params.validate());
  params.robot_radius = -0.1;
  expectRejected(params, "robot_radius");
  params = InflationParams();
  params.safety_margin = -0.01;
  EXPECT_THROW(params.validate(), std::invalid_argument);
  params = InflationParams();
  params.occupied_threshold = 0;
  EXPECT_THROW(params.validate(), std::invalid_argument);
  params.occupied_threshold = 101;
  EXPECT_THROW(params.validate(), std::invalid_argument);
}

/// Brute force: distance from a grid point [cells] to the nearest obstacle square of the map or
/// to the outside of the map [cells].
double bruteForceClearance(const OccupancyGrid& map, const InflationParams& params, double x,
                           double y)
{
  double best = std::min({x, y, map.width() - x, map.height() - y});
  for (int row = 0; row < map.height(); ++row)
    for (int col = 0; col < map.width(); ++col)
      if (isObstacleCell(map.at({col, row}), params))
      {
        const double dx = std::max({col - x, 0.0, x - (col + 1)});
        const double dy = std::max({row - y, 0.0, y - (row + 1)});
        best = std::min(best, std::hypot(dx, dy));
      }
  return std::max(best, 0.0);
}

TEST(ClearanceField, CentreClearanceIsTheExactDistanceToTheCellSquares)
{
  const InflationParams params{0.1, false, 65, 0.03, false};
  for (unsigned seed = 1; seed <= 3; ++seed)
  {
    const OccupancyGrid map = randomObstacleMap(seed);
    const ClearanceField field(map, params);
    for (int row = 0; row < map.height(); ++row)
      for (int col = 0; col < map.width(); ++col)
        ASSERT_NEAR(field.centreClearance(col, row),
                    bruteForceClearance(map, params, col + 0.5, row + 0.5), 1e-9)
            << "cell " << col << ", " << row << " seed " << seed;
  }
}

TEST(ClearanceField, PointClearanceIsExactNearTheRequiredClearance)
{
  const InflationParams params{0.1, false, 65, 0.03, false};  // 2.6 cells at 5 cm
  const OccupancyGrid map = randomObstacleMap(2);
  const ClearanceField field(map, params);
  EXPECT_NEAR(field.requiredClearance(), 2.6, 1e-12);
  std::mt19937 generator(5);
  std::uniform_real_distribution<double> x(0.0, map.width()), y(0.0, map.height());
  for (int sample = 0; sample < 4000; ++sample)
  {
    const double px = x(generator), py = y(generator);
    const double exact = bruteForceClearance(map, params, px, py);
    const double c = field.clearance(px, py);
    if (exact < field.requiredClearance() + ClearanceField::kExactBand)
      ASSERT_NEAR(c, exact, 1e-9) << px << ", " << py;
    else
      ASSERT_GE(c, field.requiredClearance() + ClearanceField::kExactBand - 1e-9);
    ASSERT_LE(c, exact + 1e-9);
  }
}

/// Property: every point the field admits is accepted by the simulator's collision check
/// (discHitsObstacle with robot_radius + safety_margin) and by the corner check (isFree on the
/// configuration grid); and every refused point is refused for a reason the simulator sees with
/// a hair more radius (no clearance lost).
TEST(ClearanceField, AdmitsExactlyWhatTheSimulatorAndTheCornerCheckAccept)
{
  InflationParams params;  // robot_radius 0.2, safety_margin 0.03
  params.robot_radius = 0.08;
  for (unsigned seed = 1; seed <= 3; ++seed)
  {
    const OccupancyGrid map = randomObstacleMap(seed);
    const ClearanceField field(map, params);
    const double radius = params.robot_radius + params.safety_margin;
    std::mt19937 generator(seed + 10);
    std::uniform_real_distribution<double> x(0.0, map.width()), y(0.0, map.height());
    int admitted = 0;
    for (int sample = 0; sample < 5000; ++sample)
    {
      const double gx = x(generator), gy = y(generator);
      double wx = 0.0, wy = 0.0;  // the map frame: origin (0.3, -0.2), no rotation
      wx = 0.3 + gx * map.resolution();
      wy = -0.2 + gy * map.resolution();
      const bool inside = gx > radius / map.resolution() && gy > radius / map.resolution() &&
                          gx < map.width() - radius / map.resolution() &&
                          gy < map.height() - radius / map.resolution();
      if (field.isAdmissible(gx, gy))
      {
        ++admitted;
        ASSERT_FALSE(discHitsObstacle(map, wx, wy, radius, 65)) << gx << ", " << gy;
        ASSERT_TRUE(isFree(field.cellMap(), Eigen::Vector2d(wx, wy))) << gx << ", " << gy;
      }
      else if (inside)
      {
        ASSERT_TRUE(discHitsObstacle(map, wx, wy, radius + 1e-6 * map.resolution() + 1e-9, 65))
            << gx << ", " << gy;
      }
    }
    EXPECT_GT(admitted, 1000);
  }
}

/// Property (issue 13 point 3, found by the soak): with the defaults (robot_radius 0.2 m,
/// safety_margin 0.03 m at 0.05 m/cell) the corner check accepts every point the planner admits,
/// and every point it accepts is clear of the simulator's contact (robot_radius); on the cell
/// values alone it is not: a partly free cell holds points a cell diagonal nearer the wall than
/// the required clearance, inside the contact (the soak's contacts at x = 1.500, 0.200 m from a
/// wall face, the edge of such a cell).
TEST(ClearanceField, TheCornerCheckAcceptsWhatThePlannerAdmitsAndNothingTheSimulatorTouches)
{
  const InflationParams params;  // robot_radius 0.2, safety_margin 0.03
  const double corner_clearance = params.robot_radius + 0.02;  // corner_clearance_margin
  for (unsigned seed = 1; seed <= 3; ++seed)
  {
    OccupancyGrid map(100, 80, 0.05, {0.3, -0.2, 0.0});
    std::mt19937 generator(seed);
    std::bernoulli_distribution is_obstacle(0.004);
    for (int row = 0; row < map.height(); ++row)
      for (int col = 0; col < map.width(); ++col)
        if (is_obstacle(generator))
          map.set({col, row}, kOccupiedCell);
    const ClearanceField field(map, params);
    std::uniform_real_distribution<double> x(0.0, map.width()), y(0.0, map.height());
    int admitted = 0, accepted = 0, accepted_by_cells_in_contact = 0;
    for (int sample = 0; sample < 20000; ++sample)
    {
      const double gx = x(generator), gy = y(generator);
      const Eigen::Vector2d world(0.3 + gx * map.resolution(), -0.2 + gy * map.resolution());
      const bool contact = discHitsObstacle(map, world.x(), world.y(), params.robot_radius, 65);
      const bool clear = isClear(field.cellMap(), world, corner_clearance);
      if (field.isAdmissible(gx, gy))
      {
        ++admitted;
        ASSERT_TRUE(clear) << gx << ", " << gy << " seed " << seed;
      }
      if (clear)
      {
        ++accepted;
        ASSERT_FALSE(discHitsObstacle(map, world.x(), world.y(), corner_clearance - 1e-9, 65))
            << gx << ", " << gy << " seed " << seed;
      }
      if (isFree(field.cellMap(), world) && contact)
        ++accepted_by_cells_in_contact;
    }
    EXPECT_GT(admitted, 1000) << "seed " << seed;
    EXPECT_GT(accepted, admitted) << "seed " << seed;
    EXPECT_GT(accepted_by_cells_in_contact, 0) << "seed " << seed;
  }
}

TEST(ClearanceField, ObstacleDistanceIsTheExactDistanceToTheCellSquaresAndTheBorder)
{
  OccupancyGrid cells(20, 10, 0.05, {1.0, 2.0, 0.0}, kFreeCell);
  cells.set({10, 5}, kOccupiedCell);  // the square [1.5, 1.55] x [2.25, 2.3]
  cells.set({12, 5}, kInflatedCell);  // not an obstacle: only kOccupiedCell counts
  EXPECT_NEAR(obstacleDistance(cells, {1.3, 2.27}, 1.0), 0.2, 1e-12);  // left of the square
  EXPECT_NEAR(obstacleDistance(cells, {1.55 + 0.03, 2.3 + 0.04}, 1.0), 0.05, 1e-12);  // corner
  EXPECT_NEAR(obstacleDistance(cells, {1.3, 2.27}, 0.1), 0.1, 1e-12);    // nothing within reach
  EXPECT_NEAR(obstacleDistance(cells, {1.02, 2.27}, 1.0), 0.02, 1e-12);  // the grid's border
  EXPECT_FALSE(isClear(cells, {1.3, 2.27}, 0.2 + 1e-9));
  EXPECT_TRUE(isClear(cells, {1.3, 2.27}, 0.2 - 1e-9));
  EXPECT_FALSE(isClear(cells, {1.62, 2.27}, 0.0));  // in the inflated cell: not free
}

/// Property: a segment the field admits has every densely sampled point clear of the obstacles
/// by the radius; and the sphere tracing refuses a segment through the zone.
TEST(ClearanceField, AdmittedSegmentsKeepTheClearanceEverywhere)
{
  InflationParams params;
  params.robot_radius = 0.06;
  const OccupancyGrid map = randomObstacleMap(1);
  const ClearanceField field(map, params);
  const double radius = params.robot_radius + params.safety_margin;
  std::mt19937 generator(7);
  std::uniform_real_distribution<double> x(0.0, map.width()), y(0.0, map.height());
  int admitted = 0, refused_with_admissible_ends = 0;
  for (int trial = 0; trial < 3000; ++trial)
  {
    const double x0 = x(generator), y0 = y(generator);
    const double x1 = x0 + (x(generator) - x0) * 0.3, y1 = y0 + (y(generator) - y0) * 0.3;
    bool dense_free = true;
    const int samples = static_cast<int>(std::hypot(x1 - x0, y1 - y0) * 200) + 2;
    for (int k = 0; k <= samples; ++k)
    {
      const double t = static_cast<double>(k) / samples;
      const double gx = x0 + t * (x1 - x0), gy = y0 + t * (y1 - y0);
      if (field.clearance(gx, gy) <= field.requiredClearance() ||
          discHitsObstacle(map, 0.3 + gx * map.resolution(), -0.2 + gy * map.resolution(), radius,
                           65))
        dense_free = false;
    }
    if (field.isSegmentAdmissible(x0, y0, x1, y1))
    {
      ++admitted;
      ASSERT_TRUE(dense_free) << x0 << ", " << y0 << " -> " << x1 << ", " << y1;
    }
    else if (field.isAdmissible(x0, y0) && field.isAdmissible(x1, y1))
    {
      ++refused_with_admissible_ends;
    }
  }
  EXPECT_GT(admitted, 300);
  EXPECT_GT(refused_with_admissible_ends, 10);
}

/// Brute force: distance from the segment to the nearest obstacle square of the map or to the
/// outside of the map [cells]; the distance to a square is convex along the segment, so a
/// ternary search over the segment's parameter finds it.
double bruteForceSegmentClearance(const OccupancyGrid& map, const InflationParams& params,
                                  double x0, double y0, double x1, double y1)
{
  // The outside: the distance to it is concave along the segment, least at an end.
  double best = std::min(
      {x0, y0, map.width() - x0, map.height() - y0, x1, y1, map.width() - x1, map.height() - y1});
  for (int row = 0; row < map.height(); ++row)
    for (int col = 0; col < map.width(); ++col)
    {
      if (!isObstacleCell(map.at({col, row}), params))
        continue;
      const auto to_square = [&](double t)
      {
        const double x = x0 + t * (x1 - x0), y = y0 + t * (y1 - y0);
        return std::hypot(std::max({col - x, 0.0, x - (col + 1)}),
                          std::max({row - y, 0.0, y - (row + 1)}));
      };
      double lo = 0.0, hi = 1.0;
      for (int k = 0; k < 200; ++k)
      {
        const double a = lo + (hi - lo) / 3.0, b = hi - (hi - lo) / 3.0;
        (to_square(a) <= to_square(b) ? hi : lo) = to_square(a) <= to_square(b) ? b : a;
      }
      best = std::min({best, to_square(lo), to_square(0.0), to_square(1.0)});
    }
  return std::max(best, 0.0);
}

/// Property: the sphere tracing with its exact pieces decides a segment exactly as the exact
/// distance from the segment to every obstacle square does (admitted exactly when it keeps more
/// than the required clearance + kSlack), away from the threshold by more than the brute
/// force's accuracy; with a robot-sized clearance, where the exact pieces' windows span several
/// cells and most of a window's obstacle squares go on cheap bounds.
TEST(ClearanceField, SegmentAdmissibilityIsTheExactSegmentClearance)
{
  for (const double robot_radius : {0.0, 0.06, 0.17})
  {
    InflationParams params;
    params.robot_radius = robot_radius;
    const OccupancyGrid map = randomObstacleMap(2);
    const ClearanceField field(map, params);
    const double threshold = field.requiredClearance() + ClearanceField::kSlack;
    std::mt19937 generator(11);
    std::uniform_real_distribution<double> x(0.0, map.width()), y(0.0, map.height());
    int admitted = 0, refused = 0;
    for (int trial = 0; trial < 1500; ++trial)
    {
      const double x0 = x(generator), y0 = y(generator);
      const double x1 = x0 + (x(generator) - x0) * 0.4, y1 = y0 + (y(generator) - y0) * 0.4;
      const double clearance = bruteForceSegmentClearance(map, params, x0, y0, x1, y1);
      if (std::abs(clearance - threshold) < 1e-7)
        continue;
      const bool admissible = field.isSegmentAdmissible(x0, y0, x1, y1);
      ASSERT_EQ(admissible, clearance > threshold)
          << "radius " << robot_radius << ": " << x0 << ", " << y0 << " -> " << x1 << ", " << y1
          << " clearance " << clearance << " required " << threshold;
      ++(admissible ? admitted : refused);
    }
    EXPECT_GT(admitted, 50) << "radius " << robot_radius;
    EXPECT_GT(refused, 50) << "radius " << robot_radius;
  }
}

TEST(ClearanceField, ConfigurationGridMarksCentresAndPartlyFreeCells)
{
  // One obstacle cell in the middle of a 11 x 11 grid at 1 m, required clearance 1.3 m.
  OccupancyGrid map(11, 11, 1.0, {});
  map.set({5, 5}, kOccupiedCell);
  const ClearanceField field(map, {1.3, true, 65, 0.0, false});
  const OccupancyGrid& cells = field.cellMap();
  EXPECT_EQ(cells.at({5, 5}), kOccupiedCell);
  EXPECT_EQ(cells.at({6, 5}), kInflatedCell);    // centre 0.5 away: no point beyond 1.21
  EXPECT_EQ(cells.at({6, 6}), kPartlyFreeCell);  // centre 0.71 away, far corner 1.41
  EXPECT_EQ(cells.at({7, 5}), kFreeCell);        // centre 1.5 away
  EXPECT_EQ(cells.at({0, 5}), kInflatedCell);    // the border is a wall
  EXPECT_EQ(cells.at({2, 2}), kFreeCell);
  EXPECT_TRUE(field.isAdmissible(7.0, 3.9));   // 1.49 from the square
  EXPECT_TRUE(field.isAdmissible(7.0, 7.0));   // the far corner of (6, 6): 1.41 away
  EXPECT_FALSE(field.isAdmissible(6.9, 6.0));  // 0.9 from the square
}

}  // namespace
}  // namespace diff_drive_nav
