/// \file
/// The synthetic world of the localisation tests: an asymmetric walled area and its scans
/// (ray cast by the simulator's LaserScanner), so every pose offset has a known answer.
#pragma once

#include <cmath>
#include <limits>
#include <vector>

#include "diff_drive_nav/core/kinematics.h"
#include "diff_drive_nav/core/laser_scanner.h"
#include "diff_drive_nav/core/obstacles.h"
#include "diff_drive_nav/core/occupancy_grid.h"
#include "diff_drive_nav/core/scan_matcher.h"

namespace diff_drive_nav
{
namespace test_world
{
constexpr double kResolution = 0.05;
/// The laser on the robot, as the simulator and the URDF have it.
const Pose2D kMount{0.1, 0.0, 0.0};

/// Fills the cells whose centres lie in [x0, x1] x [y0, y1] [m] with value.
inline void fillBox(OccupancyGrid& grid, double x0, double y0, double x1, double y1,
                    std::int8_t value = kOccupiedCell)
{
  for (int row = 0; row < grid.height(); ++row)
    for (int col = 0; col < grid.width(); ++col)
    {
      double x = 0.0, y = 0.0;
      grid.cellCenter({col, row}, x, y);
      if (x >= x0 && x <= x1 && y >= y0 && y <= y1)
        grid.set({col, row}, value);
    }
}

/// 10 m x 8 m: outer walls 0.1 m thick, a wall from the south side, a pillar, an L in the
/// north-east: no symmetry that could fool a matcher.
inline OccupancyGrid world()
{
  OccupancyGrid grid(200, 160, kResolution, Pose2D{0.0, 0.0, 0.0}, kFreeCell);
  fillBox(grid, 0.0, 0.0, 10.0, 0.1);
  fillBox(grid, 0.0, 7.9, 10.0, 8.0);
  fillBox(grid, 0.0, 0.0, 0.1, 8.0);
  fillBox(grid, 9.9, 0.0, 10.0, 8.0);
  fillBox(grid, 4.0, 0.0, 4.1, 4.5);  // wall from the south
  fillBox(grid, 2.0, 5.5, 2.6, 6.0);  // pillar
  fillBox(grid, 6.5, 5.0, 8.5, 5.1);  // L, long side
  fillBox(grid, 6.5, 5.0, 6.6, 6.5);  // L, short side
  fillBox(grid, 7.5, 1.5, 7.8, 1.8);  // small box
  return grid;
}

/// A 360-beam scan of the world with the robot at pose, and its points.
inline ScanPoints scanAt(const OccupancyGrid& grid, const Pose2D& robot, unsigned seed = 1,
                         double noise = 0.005)
{
  LaserScanParams params;
  params.range_noise = noise;
  LaserScanner scanner(params, seed);
  const std::vector<float> ranges =
      scanner.scan(composePoses(robot, kMount), &grid, 65, ObstacleSet());
  RangeScan scan;
  scan.angle_min = params.angleMin();
  scan.angle_increment = params.angleIncrement();
  scan.range_min = params.range_min;
  scan.range_max = params.range_max;
  scan.ranges = ranges;
  return toScanPoints(scan, kMount);
}

/// The same, as ranges (for the bad-input tests).
inline RangeScan rangesAt(const OccupancyGrid& grid, const Pose2D& robot)
{
  LaserScanParams params;
  LaserScanner scanner(params, 1);
  RangeScan scan;
  scan.angle_min = params.angleMin();
  scan.angle_increment = params.angleIncrement();
  scan.range_min = params.range_min;
  scan.range_max = params.range_max;
  scan.ranges = scanner.scan(composePoses(robot, kMount), &grid, 65, ObstacleSet());
  return scan;
}

}  // namespace test_world
}  // namespace diff_drive_nav
