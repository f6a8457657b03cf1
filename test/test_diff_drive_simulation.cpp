#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "diff_drive_nav/core/diff_drive_simulation.h"
#include "diff_drive_nav/core/footprint.h"
#include "diff_drive_nav/core/kinematics.h"
#include "diff_drive_nav/core/laser_scanner.h"
#include "diff_drive_nav/core/wheel_encoder.h"

namespace diff_drive_nav
{
namespace
{
constexpr double kTwoPi = 2.0 * M_PI;

/// 4 m x 4 m grid at 5 cm, free, with a wall on the columns x >= wall_x.
OccupancyGrid gridWithWall(double wall_x)
{
  OccupancyGrid grid(80, 80, 0.05, Pose2D{0.0, 0.0, 0.0});
  for (int row = 0; row < 80; ++row)
    for (int col = static_cast<int>(std::lround(wall_x / 0.05)); col < 80; ++col)
      grid.set({col, row}, kOccupiedCell);
  return grid;
}

SimulationParams noiseless()
{
  SimulationParams params;
  params.encoder.noise = 0.0;
  params.encoder.ticks_per_revolution = 0;
  return params;
}

TEST(Footprint, DiscAgainstCells)
{
  const OccupancyGrid grid = gridWithWall(2.0);
  EXPECT_FALSE(discHitsObstacle(grid, 1.7, 1.0, 0.2, 65));
  EXPECT_TRUE(discHitsObstacle(grid, 1.81, 1.0, 0.2, 65));
  EXPECT_FALSE(discHitsObstacle(grid, 1.79, 1.0, 0.2, 65));
  EXPECT_TRUE(discHitsObstacle(grid, 2.5, 1.0, 0.0, 65));    // a point inside the wall
  EXPECT_FALSE(discHitsObstacle(grid, 1.8, 1.0, 0.2, 101));  // nothing is that occupied
}

TEST(Footprint, UnknownAndOffTheGridAreFree)
{
  OccupancyGrid grid(10, 10, 0.1, Pose2D{0.0, 0.0, 0.0}, kUnknownCell);
  EXPECT_FALSE(discHitsObstacle(grid, 0.5, 0.5, 0.3, 65));
  EXPECT_FALSE(discHitsObstacle(grid, -5.0, -5.0, 0.3, 65));
}

TEST(Footprint, RotatedGrid)
{
  // A grid turned by 90 degrees: its columns run along the map's y axis.
  OccupancyGrid grid(10, 10, 0.1, Pose2D{0.0, 0.0, M_PI / 2.0});
  grid.set({5, 0},
           kOccupiedCell);  // grid (0.5..0.6, 0..0.1) -> map x in (-0.1, 0), y in (0.5, 0.6)
  EXPECT_TRUE(discHitsObstacle(grid, -0.05, 0.55, 0.01, 65));
  EXPECT_FALSE(discHitsObstacle(grid, 0.55, -0.05, 0.01, 65));
}

TEST(WheelEncoder, QuantisesToWholeTicks)
{
  EncoderParams params;
  params.ticks_per_revolution = 100;
  params.noise = 0.0;
  WheelEncoder encoder(params);
  std::mt19937 random(1);
  encoder.advance(kTwoPi * 0.255, random);
  EXPECT_EQ(encoder.ticks(), 25);
  EXPECT_NEAR(encoder.position(), kTwoPi * 0.25, 1e-12);
  encoder.advance(-kTwoPi * 0.5, random);
  EXPECT_EQ(encoder.ticks(), -25);  // floor(-24.5)
}

TEST(WheelEncoder, ErrorGrowsWithTheSquareRootOfTheAngle)
{
  EncoderParams params;
  params.ticks_per_revolution = 0;
  params.noise = 0.01;
  std::mt19937 random(3);
  // Many encoders turning 400 rad in 0.1 rad steps: spread noise * sqrt(400) = 0.2 rad.
  const int encoders = 400;
  double sum_squares = 0.0;
  for (int e = 0; e < encoders; ++e)
  {
    WheelEncoder encoder(params);
    for (int k = 0; k < 4000; ++k)
      encoder.advance(0.1, random);
    sum_squares += std::pow(encoder.countedAngle() - 400.0, 2);
  }
  EXPECT_NEAR(std::sqrt(sum_squares / encoders), 0.2, 0.02);
}

TEST(DiffDriveSimulation, ConstantVoltageDrivesTheMotorModel)
{
  DiffDriveSimulation robot(noiseless(), Pose2D());
  for (int k = 0; k < 400; ++k)
    robot.stepMotors({4.0, 4.0}, 0.0025);
  const double steady = 1.5 * 4.0;
  const double t = 1.0;
  const double angle = steady * (t - 0.1 * (1.0 - std::exp(-t / 0.1)));
  EXPECT_NEAR(robot.wheelSpeeds().right, steady * (1.0 - std::exp(-10.0)), 1e-9);
  EXPECT_NEAR(robot.encoderPositions().left, angle, 1e-9);
  EXPECT_NEAR(robot.pose().x, 0.05 * angle, 1e-9);
  EXPECT_NEAR(robot.pose().y, 0.0, 1e-12);
}

TEST(DiffDriveSimulation, IdealModeFollowsTheTwistExactly)
{
  DiffDriveSimulation robot(noiseless(), Pose2D{1.0, 1.0, 0.0});
  for (int k = 0; k < 400; ++k)
    robot.stepTwist({0.3, 0.5}, 0.01);
  const Pose2D expected = integrateUnicycle({1.0, 1.0, 0.0}, {0.3, 0.5}, 4.0);
  EXPECT_NEAR(robot.pose().x, expected.x, 1e-9);
  EXPECT_NEAR(robot.pose().y, expected.y, 1e-9);
  const WheelSpeeds wheels = inverseKinematics(RobotParams().geometry(), {0.3, 0.5});
  EXPECT_NEAR(robot.encoderPositions().right, wheels.right * 4.0, 1e-9);
}

TEST(DiffDriveSimulation, WallStopsTheRobotAtTheContact)
{
  DiffDriveSimulation robot(noiseless(), Pose2D{1.0, 1.0, 0.0});
  robot.setMap(gridWithWall(2.0));
  for (int k = 0; k < 1000; ++k)
    robot.stepTwist({0.5, 0.0}, 0.0025);  // 1.25 m of command, 0.8 m to the contact
  EXPECT_TRUE(robot.inCollision());
  EXPECT_EQ(robot.contacts(), 1);
  EXPECT_LE(robot.pose().x, 1.8);
  EXPECT_GT(robot.pose().x, 1.8 - 0.5 * 0.0025 - 1e-9);
  EXPECT_EQ(robot.twist().v, 0.0);
  // Turning in place at the wall is allowed, and backing away ends the contact.
  robot.stepTwist({0.0, 1.0}, 0.1);
  EXPECT_NEAR(robot.pose().theta, 0.1, 1e-12);
  robot.stepTwist({-0.5, 0.0}, 0.1);
  EXPECT_FALSE(robot.inCollision());
}

TEST(ClosedWorld, UnknownCellsAndARingAroundTheMapAreWalls)
{
  OccupancyGrid map(4, 3, 0.1, Pose2D{1.0, 2.0, M_PI / 2.0});
  map.set({1, 1}, kUnknownCell);
  map.set({2, 1}, kOccupiedCell);
  map.set({3, 2}, 30);
  const OccupancyGrid world = closedWorld(map);
  ASSERT_EQ(world.width(), 6);
  ASSERT_EQ(world.height(), 5);
  for (int row = 0; row < map.height(); ++row)
    for (int col = 0; col < map.width(); ++col)
    {
      // Every cell of the map keeps its place in the map frame (the grid is rotated).
      double x = 0.0, y = 0.0, wx = 0.0, wy = 0.0;
      map.cellCenter({col, row}, x, y);
      world.cellCenter({col + 1, row + 1}, wx, wy);
      EXPECT_NEAR(wx, x, 1e-12);
      EXPECT_NEAR(wy, y, 1e-12);
    }
  EXPECT_EQ(world.at({2, 2}), kOccupiedCell);  // was unknown
  EXPECT_EQ(world.at({3, 2}), kOccupiedCell);
  EXPECT_EQ(world.at({4, 3}), 30);
  EXPECT_EQ(world.at({1, 1}), kFreeCell);
  for (int col = 0; col < world.width(); ++col)
    EXPECT_TRUE(world.at({col, 0}) == kOccupiedCell && world.at({col, 4}) == kOccupiedCell);
  for (int row = 0; row < world.height(); ++row)
    EXPECT_TRUE(world.at({0, row}) == kOccupiedCell && world.at({5, row}) == kOccupiedCell);
  EXPECT_EQ(closedWorld(OccupancyGrid()).width(), 0);
}

TEST(DiffDriveSimulation, AnUnknownWallStopsTheRobotAndTheLaserSeesIt)
{
  // A wall drawn in grey, as in willow's image: unknown in trinary mode.
  OccupancyGrid map(80, 80, 0.05, Pose2D{0.0, 0.0, 0.0});
  for (int row = 0; row < 80; ++row)
    map.set({40, row}, kUnknownCell);
  DiffDriveSimulation robot(noiseless(), Pose2D{1.0, 1.0, 0.0});
  robot.setMap(map);
  EXPECT_NEAR(castRay(robot.map(), 65, 1.0, 1.0, 0.0, 5.0), 1.0, 1e-9);
  for (int k = 0; k < 1000; ++k)
    robot.stepTwist({0.5, 0.0}, 0.0025);
  EXPECT_TRUE(robot.inCollision());
  EXPECT_LE(robot.pose().x, 1.8);
}

TEST(DiffDriveSimulation, TheMapsEdgeIsAWall)
{
  // A map free up to its edge: the robot must not drive off it, and the laser sees the edge.
  const OccupancyGrid map(80, 80, 0.05, Pose2D{0.0, 0.0, 0.0});
  DiffDriveSimulation robot(noiseless(), Pose2D{1.0, 1.0, M_PI});
  robot.setMap(map);
  EXPECT_NEAR(castRay(robot.map(), 65, 1.0, 1.0, M_PI, 5.0), 1.0, 1e-9);
  EXPECT_NEAR(castRay(robot.map(), 65, 1.0, 1.0, M_PI / 2.0, 5.0), 3.0, 1e-9);
  for (int k = 0; k < 1000; ++k)
    robot.stepTwist({0.5, 0.0}, 0.0025);
  EXPECT_TRUE(robot.inCollision());
  EXPECT_GE(robot.pose().x, 0.2);
}

TEST(DiffDriveSimulation, NoMapNoCollision)
{
  DiffDriveSimulation robot(noiseless(), Pose2D{1.0, 1.0, 0.0});
  for (int k = 0; k < 100; ++k)
    robot.stepTwist({0.5, 0.0}, 0.1);
  EXPECT_NEAR(robot.pose().x, 6.0, 1e-9);
  EXPECT_FALSE(robot.inCollision());
}

TEST(DiffDriveSimulation, RejectsBadParameters)
{
  SimulationParams params;
  params.occupied_threshold = 0;
  EXPECT_THROW(params.validate(), std::invalid_argument);
  params = SimulationParams();
  params.encoder.ticks_per_revolution = -1;
  EXPECT_THROW(params.validate(), std::invalid_argument);
  params = SimulationParams();
  params.velocity_noise = -1.0;
  EXPECT_THROW(params.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace diff_drive_nav
