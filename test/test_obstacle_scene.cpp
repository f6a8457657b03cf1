// The controller's view of the obstacles (core/obstacle_scene.h): the two rules of the free
// length (unexplained points within the corridor, any point within the bare radius), and the
// obstacle layer marked for a detour, cleared where later scans see through it.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "diff_drive_nav/core/obstacle_layer.h"
#include "diff_drive_nav/core/obstacle_scene.h"
#include "reference_curves.h"

namespace diff_drive_nav
{
namespace
{
constexpr double kRobotRadius = 0.2;  // config/robot.yaml [m]
/// Fast enough that the look-ahead (the stopping distance plus margins) covers the test's
/// points: 2 m/s * 0.2 s + (2 m/s)^2 / (2 * 0.5 m/s^2) + 0.15 m = 4.55 m.
constexpr double kMaxSpeed = 2.0;
constexpr double kSameInputs = 0.0;   // the scene calls freePathLength on the same points
constexpr double kFloatRange = 1e-6;  // ranges travel as float [m]

/// 5 m x 2 m of free cells, y from -1 m; a wall 10 cm thick at x = 2 m for 0 <= y < 0.3 m.
OccupancyGrid mapWithWall()
{
  OccupancyGrid map(100, 40, 0.05, Pose2D{0.0, -1.0, 0.0}, kFreeCell);
  for (int col = 40; col < 42; ++col)
    for (int row = 20; row < 26; ++row)
      map.set({col, row}, kOccupiedCell);
  return map;
}

/// One beam from a laser at `laser` that returns at the map point (x, y).
LaserScanData beamTo(const Pose2D& laser, double x, double y)
{
  LaserScanData scan;
  scan.laser = laser;
  scan.angle_min = std::atan2(y - laser.y, x - laser.x) - laser.theta;
  scan.angle_increment = 0.01;
  scan.ranges = {static_cast<float>(std::hypot(x - laser.x, y - laser.y))};
  scan.range_min = 0.05;
  scan.range_max = 6.0;
  return scan;
}

double freeLengthOf(const ObstacleScene& scene, const ReferenceTrajectory& path)
{
  return scene.freeLength(path, 0.0, kMaxSpeed);
}

TEST(ObstacleScene, AnUnexplainedPointBlocksWithinTheCorridor)
{
  const ObstacleGuardParams params;  // corridor_margin 2 cm
  const StraightReference line(3.0, 10.0);
  ObstacleScene scene(params, kRobotRadius);
  EXPECT_TRUE(std::isinf(freeLengthOf(scene, line))) << "no scan yet";
  // 21 cm beside the path: outside the bare radius, inside the 22 cm corridor.
  scene.addScan(beamTo({0.0, 0.0, 0.0}, 2.0, 0.21));
  ASSERT_EQ(scene.scanPoints().size(), 1u);
  EXPECT_NEAR(scene.scanPoints()[0].y, 0.21, kFloatRange);
  ASSERT_EQ(scene.unexplainedPoints().size(), 1u) << "no map explains it";
  const double corridor = kRobotRadius + params.corridor_margin;
  const double expected = freePathLength(line, 0.0, params.horizon(kMaxSpeed), corridor,
                                         scene.unexplainedPoints(), params.sample_time);
  EXPECT_NEAR(freeLengthOf(scene, line), expected, kSameInputs);
  // The disc of 22 cm first holds the point 6.6 cm before x = 2 m.
  EXPECT_NEAR(freeLengthOf(scene, line), 2.0 - std::sqrt(corridor * corridor - 0.21 * 0.21), 1e-4);
}

TEST(ObstacleScene, AWallPointBlocksOnlyWithinTheBareRadius)
{
  const ObstacleGuardParams params;
  const StraightReference line(3.0, 10.0);
  ObstacleScene scene(params, kRobotRadius);
  scene.setMap(mapWithWall());
  // The same point as above, now on the wall: explained, and outside the bare radius.
  scene.addScan(beamTo({0.0, 0.0, 0.0}, 2.0, 0.21));
  EXPECT_TRUE(scene.unexplainedPoints().empty());
  EXPECT_TRUE(std::isinf(freeLengthOf(scene, line)));
  // A wall point 10 cm beside the path: the robot would touch it.
  scene.addScan(beamTo({0.0, 0.0, 0.0}, 2.0, 0.1));
  EXPECT_TRUE(scene.unexplainedPoints().empty());
  const double expected = freePathLength(line, 0.0, params.horizon(kMaxSpeed), kRobotRadius,
                                         scene.scanPoints(), params.sample_time);
  EXPECT_NEAR(freeLengthOf(scene, line), expected, kSameInputs);
  EXPECT_NEAR(freeLengthOf(scene, line), 2.0 - std::sqrt(0.2 * 0.2 - 0.1 * 0.1), 1e-4);
}

TEST(ObstacleScene, DetourLayerIsMarkedKeptClearedAndStartedAfreshByANewMap)
{
  ObstacleScene scene(ObstacleGuardParams(), kRobotRadius);
  scene.addScan(beamTo({0.0, 0.02, 0.0}, 1.0, 0.02));
  EXPECT_FALSE(scene.markUnexplained()) << "no map to mark it on";
  EXPECT_EQ(scene.layer(), nullptr);
  EXPECT_EQ(scene.clearLayer(), 0u);

  scene.setMap(mapWithWall());
  scene.addScan(beamTo({0.0, 0.02, 0.0}, 1.0, 0.02));  // an obstacle in free space
  ASSERT_TRUE(scene.markUnexplained());
  ASSERT_NE(scene.layer(), nullptr);
  CellIndex cell;
  ASSERT_TRUE(scene.layer()->worldToCell(1.0, 0.02, cell));
  EXPECT_EQ(scene.layer()->at(cell), kOccupiedCell);
  EXPECT_EQ(scene.map()->at(cell), kFreeCell) << "the static map stays as it is";
  EXPECT_EQ(markedCells(*scene.layer(), *scene.map()), 1u);

  // Seen again from nearer: it stays (its own cell is not seen through).
  EXPECT_EQ(scene.addScan(beamTo({0.5, 0.02, 0.0}, 1.0, 0.02)), 0u);
  EXPECT_EQ(scene.layer()->at(cell), kOccupiedCell);
  // Gone: a beam along the same line returns 1.5 m further; the cell is cleared.
  EXPECT_EQ(scene.addScan(beamTo({0.0, 0.02, 0.0}, 1.8, 0.02)), 1u);
  EXPECT_EQ(scene.layer()->at(cell), kFreeCell);

  scene.markUnexplained();  // the point at 1.8 m
  EXPECT_EQ(scene.clearLayer(), 1u);
  EXPECT_EQ(markedCells(*scene.layer(), *scene.map()), 0u) << "the layer is /map again";
  scene.setMap(mapWithWall());
  EXPECT_EQ(scene.layer(), nullptr);
}

}  // namespace
}  // namespace diff_drive_nav
