#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>

#include "diff_drive_nav/core/diff_drive_simulation.h"
#include "diff_drive_nav/core/laser_scanner.h"
#include "diff_drive_nav/core/obstacles.h"
#include "expect_rejected.h"

namespace diff_drive_nav
{
namespace
{
/// Exact to rounding: the ray casts are closed-form.
constexpr double kExact = 1e-9;
constexpr std::int8_t kThreshold = 65;

/// 4 m x 4 m at 5 cm, free, walls on the columns x >= 2.5 m (face at x = 2.5 m).
OccupancyGrid gridWithWall()
{
  OccupancyGrid grid(80, 80, 0.05, Pose2D{0.0, 0.0, 0.0});
  for (int row = 0; row < 80; ++row)
    for (int col = 50; col < 80; ++col)
      grid.set({col, row}, kOccupiedCell);
  return grid;
}

TEST(CastRay, WallAtKnownRangeFromEveryAngleThatMeetsIt)
{
  const OccupancyGrid grid = gridWithWall();
  for (double angle = -0.9; angle <= 0.9; angle += 0.1)  // rays that reach the wall on the grid
    EXPECT_NEAR(castRay(grid, kThreshold, 1.0, 2.0, angle, 10.0), 1.5 / std::cos(angle), kExact)
        << "angle " << angle;
}

TEST(CastRay, NothingWithinRangeOrBehind)
{
  const OccupancyGrid grid = gridWithWall();
  EXPECT_TRUE(std::isinf(castRay(grid, kThreshold, 1.0, 2.0, 0.0, 1.49)));
  EXPECT_TRUE(std::isinf(castRay(grid, kThreshold, 1.0, 2.0, M_PI, 10.0)));
  // Off the grid is free, and an unlimited ray ends at the grid's far corner.
  EXPECT_TRUE(std::isinf(
      castRay(grid, kThreshold, 1.0, 2.0, M_PI / 2.0, std::numeric_limits<double>::infinity())));
  EXPECT_NEAR(castRay(grid, kThreshold, -3.0, 2.0, 0.0, 10.0), 5.5, kExact);
}

TEST(CastRay, InsideAWallIsZeroAndBelowThresholdIsFree)
{
  OccupancyGrid grid = gridWithWall();
  EXPECT_NEAR(castRay(grid, kThreshold, 3.0, 2.0, M_PI, 10.0), 0.0, kExact);
  grid.set({40, 40}, 50);  // a cell below the threshold on the ray
  EXPECT_NEAR(castRay(grid, kThreshold, 1.0, 2.025, 0.0, 10.0), 1.5, kExact);
}

TEST(CastRay, RotatedGridOrigin)
{
  // The same grid turned by 90 degrees: the wall face is now the line y = 2.5 m.
  OccupancyGrid grid = gridWithWall();
  OccupancyGrid turned(80, 80, 0.05, Pose2D{0.0, 0.0, M_PI / 2.0});
  turned.data() = grid.data();
  EXPECT_NEAR(castRay(turned, kThreshold, -2.0, 1.0, M_PI / 2.0, 10.0), 1.5, 1e-6);
}

TEST(ObstacleRay, CircleFromOutsideInsideAndMissing)
{
  const Obstacle circle = Obstacle::circle("c", 3.0, 1.0, 0.5);
  EXPECT_NEAR(rayDistance(circle, 0.0, 1.0, 0.0), 2.5, kExact);
  // A ray offset by h from the centre meets the circle at d - sqrt(r^2 - h^2); one turned by a
  // from the centre line has the centre at 3 sin(a) from it.
  const double h = 0.3, a = 0.1;
  EXPECT_NEAR(rayDistance(circle, 0.0, 1.0 + h, 0.0), 3.0 - std::sqrt(0.25 - h * h), kExact);
  EXPECT_NEAR(rayDistance(circle, 0.0, 1.0, a),
              3.0 * std::cos(a) - std::sqrt(0.25 - std::pow(3.0 * std::sin(a), 2)), kExact);
  EXPECT_NEAR(rayDistance(circle, 3.1, 1.0, 0.0), 0.0, kExact);
  EXPECT_TRUE(std::isinf(rayDistance(circle, 0.0, 1.6, 0.0)));
  EXPECT_TRUE(std::isinf(rayDistance(circle, 0.0, 1.0, M_PI)));
}

TEST(ObstacleRay, TurnedBox)
{
  // A 1 m x 0.4 m box at (2, 0) turned by 90 degrees: its face towards the origin is x = 1.8.
  const Obstacle box = Obstacle::box("b", {2.0, 0.0, M_PI / 2.0}, 1.0, 0.4);
  EXPECT_NEAR(rayDistance(box, 0.0, 0.0, 0.0), 1.8, kExact);
  EXPECT_NEAR(rayDistance(box, 0.0, 0.45, 0.0), 1.8, kExact);
  EXPECT_TRUE(std::isinf(rayDistance(box, 0.0, 0.55, 0.0)));
  EXPECT_NEAR(rayDistance(box, 2.0, -3.0, M_PI / 2.0), 2.5, kExact);
  EXPECT_NEAR(rayDistance(box, 2.0, 0.0, 1.0), 0.0, kExact);
}

TEST(ObstacleDisc, OverlapAtTheContactDistance)
{
  const Obstacle circle = Obstacle::circle("c", 0.0, 0.0, 0.3);
  EXPECT_TRUE(discOverlaps(circle, 0.499, 0.0, 0.2));
  EXPECT_FALSE(discOverlaps(circle, 0.501, 0.0, 0.2));
  const Obstacle box = Obstacle::box("b", {0.0, 0.0, M_PI / 4.0}, 1.0, 1.0);
  // The box corner points along +x at sqrt(0.5) from the centre.
  EXPECT_TRUE(discOverlaps(box, std::sqrt(0.5) + 0.199, 0.0, 0.2));
  EXPECT_FALSE(discOverlaps(box, std::sqrt(0.5) + 0.201, 0.0, 0.2));
}

TEST(ObstacleSet, AddReplacesByIdAndRemoves)
{
  ObstacleSet set;
  set.add(Obstacle::circle("a", 2.0, 0.0, 0.1));
  set.add(Obstacle::circle("a", 3.0, 0.0, 0.1));
  set.add(Obstacle::circle("b", 5.0, 0.0, 0.1));
  ASSERT_EQ(set.all().size(), 2u);
  EXPECT_NEAR(set.rayDistance(0.0, 0.0, 0.0), 2.9, kExact);
  EXPECT_TRUE(set.remove("a"));
  EXPECT_FALSE(set.remove("a"));
  EXPECT_NEAR(set.rayDistance(0.0, 0.0, 0.0), 4.9, kExact);
  EXPECT_THROW(set.add(Obstacle::circle("bad", 0.0, 0.0, 0.0)), std::invalid_argument);
}

LaserScanParams noiseless()
{
  LaserScanParams params;
  params.range_noise = 0.0;
  return params;
}

TEST(LaserScanner, BeamsSeeTheNearestOfMapAndObstacles)
{
  const OccupancyGrid grid = gridWithWall();
  ObstacleSet obstacles;
  obstacles.add(Obstacle::circle("c", 1.0, 3.0, 0.25));
  LaserScanParams params = noiseless();
  params.num_beams = 4;  // full circle: beams at -pi, -pi/2, 0, pi/2 from the laser's x axis
  LaserScanner scanner(params, 1);
  const std::vector<float> ranges =
      scanner.scan({1.0, 2.0, M_PI / 2.0}, &grid, kThreshold, obstacles);
  ASSERT_EQ(ranges.size(), 4u);
  EXPECT_NEAR(params.angleIncrement(), M_PI / 2.0, kExact);
  EXPECT_TRUE(std::isinf(ranges[0])) << "towards -y: nothing before the grid's edge";
  EXPECT_NEAR(ranges[1], 1.5, 1e-6) << "towards +x: the wall";
  EXPECT_NEAR(ranges[2], 0.75, 1e-6) << "towards +y: the circle, nearer than the map edge";
  EXPECT_TRUE(std::isinf(ranges[3])) << "towards -x: off the grid";
}

TEST(LaserScanner, RangeLimitsAndNoise)
{
  const OccupancyGrid grid = gridWithWall();
  LaserScanParams params;
  params.fov = 0.2;
  params.num_beams = 2;
  params.range_noise = 0.01;
  params.range_max = 2.0;
  EXPECT_NEAR(params.angleMin(), -0.1, kExact);
  EXPECT_NEAR(params.angleIncrement(), 0.2, kExact);
  LaserScanner scanner(params, 7);
  // The wall at 1.5 / cos(0.1): the mean of many noisy scans converges to it.
  double sum = 0.0, sum_squares = 0.0;
  const int scans = 2000;
  for (int i = 0; i < scans; ++i)
  {
    const double error =
        scanner.scan({1.0, 2.0, 0.0}, &grid, kThreshold, ObstacleSet())[0] - 1.5 / std::cos(0.1);
    sum += error;
    sum_squares += error * error;
  }
  EXPECT_NEAR(sum / scans, 0.0, 5.0 * 0.01 / std::sqrt(scans));
  EXPECT_NEAR(std::sqrt(sum_squares / scans), 0.01, 0.001);
  // Beyond range_max: +inf; nearer than range_min: range_min.
  EXPECT_TRUE(std::isinf(scanner.scan({0.0, 2.0, 0.0}, &grid, kThreshold, ObstacleSet())[0]));
  params.range_noise = 0.0;
  params.range_min = 0.3;
  LaserScanner near(params, 7);
  EXPECT_NEAR(near.scan({2.4, 2.0, 0.0}, &grid, kThreshold, ObstacleSet())[0], 0.3, 1e-6);
}

TEST(LaserScanParams, ValidateNamesTheParameter)
{
  const auto message = [](const LaserScanParams& params)
  { return invalidArgumentMessage([&params] { params.validate(); }); };
  EXPECT_EQ(message(LaserScanParams()), "");
  LaserScanParams params;
  params.fov = 7.0;
  EXPECT_NE(message(params).find("laser_fov"), std::string::npos);
  params = LaserScanParams();
  params.num_beams = 1;
  EXPECT_NE(message(params).find("laser_num_beams"), std::string::npos);
  params = LaserScanParams();
  params.range_max = params.range_min;
  EXPECT_NE(message(params).find("laser_range_max"), std::string::npos);
  params = LaserScanParams();
  params.range_noise = -1.0;
  EXPECT_NE(message(params).find("laser_range_noise"), std::string::npos);
  params = LaserScanParams();
  params.rate = 0.0;
  EXPECT_NE(message(params).find("laser_rate"), std::string::npos);
}

TEST(LaserScanParams, SimulatorYamlHoldsTheStructDefaults)
{
  const YAML::Node yaml =
      YAML::LoadFile(std::string(PACKAGE_SOURCE_DIR) + "/config/simulator.yaml");
  const LaserScanParams laser;
  const std::map<std::string, double> numbers{{"laser_fov", laser.fov},
                                              {"laser_num_beams", laser.num_beams},
                                              {"laser_range_min", laser.range_min},
                                              {"laser_range_max", laser.range_max},
                                              {"laser_range_noise", laser.range_noise},
                                              {"laser_rate", laser.rate}};
  for (const auto& [name, value] : numbers)
  {
    ASSERT_TRUE(yaml[name]) << "simulator.yaml lacks " << name;
    EXPECT_NEAR(yaml[name].as<double>(), value, 1e-12) << name;
  }
  ASSERT_TRUE(yaml["obstacles"]);
  EXPECT_EQ(yaml["obstacles"].size(), 0u) << "no unplanned obstacles by default";
}

TEST(Simulation, ObstaclesBlockTheRobotLikeWalls)
{
  SimulationParams params;
  params.encoder.noise = 0.0;
  DiffDriveSimulation simulation(params, {0.0, 0.0, 0.0});
  simulation.obstacles().add(Obstacle::circle("c", 1.0, 0.0, 0.1));
  // Drive at 0.5 m/s towards it: the disc (R = 0.2) stops within a step of x = 0.7.
  for (int i = 0; i < 800; ++i)
    simulation.stepTwist({0.5, 0.0}, 0.0025);
  EXPECT_NEAR(simulation.pose().x, 0.7, 0.0025 * 0.5);
  EXPECT_LE(simulation.pose().x, 0.7);
  EXPECT_EQ(simulation.contacts(), 1);
  EXPECT_TRUE(simulation.collides({0.7, 0.0, 0.0}));
  simulation.obstacles().clear();
  EXPECT_FALSE(simulation.collides({0.7, 0.0, 0.0}));
}

}  // namespace
}  // namespace diff_drive_nav
