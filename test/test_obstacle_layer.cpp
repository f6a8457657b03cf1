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

TEST(ClearSeenThrough, RefusesALayerOfAnotherSize)
{
  OccupancyGrid layer(10, 10, kResolution, {0.0, 0.0, 0.0});
  EXPECT_THROW(clearWithBeam(layer, staticMap(), 1.0F), std::invalid_argument);
}

}  // namespace
}  // namespace diff_drive_nav
