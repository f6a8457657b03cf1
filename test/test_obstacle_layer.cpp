// Forgetting obstacles that are gone: a later scan that sees through marked cells of the
// obstacle layer gives them their static value back, and leaves the rest alone.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "diff_drive_nav/core/obstacle_guard.h"
#include "diff_drive_nav/core/obstacle_layer.h"

namespace diff_drive_nav
{
namespace
{
constexpr double kResolution = 0.05;
constexpr float kNoReturn = std::numeric_limits<float>::infinity();

/// A 4 m x 4 m free map with a wall along x = 3.5 m.
OccupancyGrid staticMap()
{
  OccupancyGrid map(80, 80, kResolution, {0.0, 0.0, 0.0});
  for (int row = 0; row < 80; ++row)
    map.set({70, row}, kOccupiedCell);
  return map;
}

/// One beam along +x from (0.5, 2.0).
std::size_t clearWithBeam(OccupancyGrid& layer, const OccupancyGrid& map, float range)
{
  return clearSeenThrough(layer, map, {0.5, 2.0, 0.0}, 0.0, 0.1, {range}, 0.05, 6.0, 0.1);
}

TEST(ClearSeenThrough, ABeamThroughAMarkedObstacleClearsItsCells)
{
  const OccupancyGrid map = staticMap();
  OccupancyGrid layer = map;
  markPoints({{2.0, 2.01}, {2.07, 2.02}}, layer);  // two cells of an obstacle that has gone
  ASSERT_EQ(markedCells(layer, map), 2u);
  EXPECT_EQ(clearWithBeam(layer, map, 3.0F), 2u);  // the beam now ends at the wall (3.5 m)
  EXPECT_EQ(markedCells(layer, map), 0u);
  // The wall itself is the static map's and stays.
  CellIndex wall;
  ASSERT_TRUE(layer.worldToCell(3.52, 2.0, wall));
  EXPECT_EQ(layer.at(wall), kOccupiedCell);
}

TEST(ClearSeenThrough, TheObstacleAnotherBeamStillHitsStays)
{
  const OccupancyGrid map = staticMap();
  OccupancyGrid layer = map;
  markPoints({{2.0, 2.01}}, layer);
  // The beam returns from the obstacle at 1.5 m: its cell is within the margin, kept.
  EXPECT_EQ(clearWithBeam(layer, map, 1.5F), 0u);
  EXPECT_EQ(markedCells(layer, map), 1u);
  // A beam that stops short of it (something nearer) says nothing about it.
  EXPECT_EQ(clearWithBeam(layer, map, 0.8F), 0u);
  EXPECT_EQ(markedCells(layer, map), 1u);
}

TEST(ClearSeenThrough, NoReturnSeesToRangeMaxAndBadBeamsAreSkipped)
{
  const OccupancyGrid map = staticMap();
  OccupancyGrid layer = map;
  markPoints({{2.0, 2.01}}, layer);
  EXPECT_EQ(clearWithBeam(layer, map, std::nanf("")), 0u);
  EXPECT_EQ(clearWithBeam(layer, map, 0.01F), 0u);  // below range_min
  EXPECT_EQ(clearWithBeam(layer, map, kNoReturn), 1u);
}

TEST(ClearSeenThrough, BeamsBesideTheObstacleLeaveIt)
{
  const OccupancyGrid map = staticMap();
  OccupancyGrid layer = map;
  markPoints({{2.0, 2.01}}, layer);
  // A beam along y = 2.2 m passes 0.2 m beside the marked cell.
  EXPECT_EQ(clearSeenThrough(layer, map, {0.5, 2.2, 0.0}, 0.0, 0.1, {kNoReturn}, 0.05, 6.0, 0.1),
            0u);
  EXPECT_EQ(markedCells(layer, map), 1u);
}

TEST(ClearSeenThrough, BeamsGrazingAMarkedWallKeepItsFace)
{
  // A marked wall along x = 2.45 m (its face, as markPoints leaves it), seen from (2.1, 1.0):
  // the beams hit it further and further up at shallower and shallower angles, each crossing
  // face cells of the others' returns first.
  const OccupancyGrid map = staticMap();
  OccupancyGrid layer = map;
  std::vector<float> ranges;
  const Pose2D laser{2.1, 1.0, 0.0};
  const double increment = 0.0175;  // 1 degree, the simulator's
  for (double angle = -1.3; angle <= 1.3; angle += increment)
  {
    const double range = 0.35 / std::cos(angle);
    ranges.push_back(static_cast<float>(range));
    markPoints({{laser.x + range * std::cos(angle), laser.y + range * std::sin(angle)}}, layer);
  }
  const std::size_t marked = markedCells(layer, map);
  ASSERT_GT(marked, 20u);
  EXPECT_EQ(clearSeenThrough(layer, map, laser, -1.3, increment, ranges, 0.05, 6.0, 0.1), 0u);
  EXPECT_EQ(markedCells(layer, map), marked);
}

TEST(ClearSeenThrough, NoCellTheBeamCrossesIsSkipped)
{
  // Every cell of a region marked; one slanted beam: each cell its centre line crosses (found
  // by sampling the line every millimetre) is cleared, wherever the line only clips a corner.
  const OccupancyGrid map = staticMap();
  OccupancyGrid layer = map;
  for (int row = 10; row < 60; ++row)
    for (int col = 10; col < 60; ++col)
      layer.set({col, row}, kOccupiedCell);
  const Pose2D laser{0.52, 0.61, 0.0};
  const double angle = 0.4363, range = 2.0, margin = 0.1;
  clearSeenThrough(layer, map, laser, angle, 0.1, {static_cast<float>(range)}, 0.05, 6.0, margin);
  // The cells within margin of the return (a square of 2 cells around its cell) stay.
  for (double s = 0.0; s <= range - margin - 2.0 * kResolution; s += 0.001)
  {
    CellIndex cell;
    ASSERT_TRUE(
        layer.worldToCell(laser.x + s * std::cos(angle), laser.y + s * std::sin(angle), cell));
    EXPECT_EQ(layer.at(cell), map.at(cell))
        << "cell " << cell.col << ", " << cell.row << " at " << s;
  }
  // Cells well off the beam stay marked.
  EXPECT_EQ(layer.at({55, 15}), kOccupiedCell);
}

TEST(ClearSeenThrough, RefusesALayerOfAnotherSize)
{
  OccupancyGrid layer(10, 10, kResolution, {0.0, 0.0, 0.0});
  EXPECT_THROW(clearWithBeam(layer, staticMap(), 1.0F), std::invalid_argument);
}

}  // namespace
}  // namespace diff_drive_nav
