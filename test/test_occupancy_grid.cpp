#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>

#include "diff_drive_nav/core/occupancy_grid.h"

namespace diff_drive_nav
{
namespace
{
TEST(OccupancyGrid, CellOfAPointAndBack)
{
  const OccupancyGrid grid(10, 5, 0.1, {1.0, 2.0, 0.0});
  CellIndex cell;
  ASSERT_TRUE(grid.worldToCell(1.25, 2.31, cell));
  EXPECT_EQ(cell.col, 2);
  EXPECT_EQ(cell.row, 3);
  double x = 0.0, y = 0.0;
  grid.cellCenter(cell, x, y);
  EXPECT_NEAR(x, 1.25, 1e-12);
  EXPECT_NEAR(y, 2.35, 1e-12);
}

TEST(OccupancyGrid, PointsOffTheGridHaveNoCell)
{
  const OccupancyGrid grid(10, 5, 0.1, {0.0, 0.0, 0.0});
  CellIndex cell{7, 7};
  EXPECT_FALSE(grid.worldToCell(-0.01, 0.2, cell));
  EXPECT_FALSE(grid.worldToCell(0.5, 0.5, cell));  // y = 0.5 is the top edge, outside
  EXPECT_FALSE(grid.worldToCell(NAN, 0.2, cell));
  EXPECT_EQ(cell.col, 7);  // untouched
}

TEST(OccupancyGrid, RotatedOrigin)
{
  // The grid's x axis points along map +y: cell (col, row) centre at (-row - 0.5, col + 0.5).
  const OccupancyGrid grid(4, 4, 1.0, {0.0, 0.0, M_PI / 2.0});
  double x = 0.0, y = 0.0;
  grid.cellCenter({2, 1}, x, y);
  EXPECT_NEAR(x, -1.5, 1e-12);
  EXPECT_NEAR(y, 2.5, 1e-12);
  CellIndex cell;
  ASSERT_TRUE(grid.worldToCell(x, y, cell));
  EXPECT_EQ(cell.col, 2);
  EXPECT_EQ(cell.row, 1);
}

TEST(OccupancyGrid, RowMajorStorage)
{
  OccupancyGrid grid(3, 2, 0.5, {0.0, 0.0, 0.0});
  grid.set({2, 1}, kOccupiedCell);
  EXPECT_EQ(grid.data()[5], kOccupiedCell);
  EXPECT_EQ(grid.at({2, 1}), kOccupiedCell);
  EXPECT_EQ(grid.at({0, 0}), kFreeCell);
}

TEST(OccupancyGrid, RejectsNonPositiveResolution)
{
  EXPECT_THROW(OccupancyGrid(2, 2, 0.0, {}), std::invalid_argument);
}

/// Every geometry a /map message can claim is checked before allocation.
TEST(GridGeometry, AcceptsAnOrdinaryMap)
{
  EXPECT_EQ(gridGeometryError(200, 160, 0.05, {-1.0, 2.0, 0.3}, 200 * 160), "");
  // The limits themselves are inside.
  EXPECT_EQ(gridGeometryError(10000, 10000, kMinGridResolution, {}, 100000000), "");
  EXPECT_EQ(gridGeometryError(1, 1, kMaxGridResolution, {}, 1), "");
}

TEST(GridGeometry, RefusesEachFaultWithItsReason)
{
  const std::uint64_t huge = 2147483647;
  const struct
  {
    std::uint64_t width, height;
    double resolution;
    Pose2D origin;
    std::uint64_t data;
    const char* reason;
  } cases[] = {
      {huge, huge, 0.05, {}, 0, "more than the limit"},  // D1: 4.6e18 cells
      {huge, huge, 0.05, {}, huge * huge, "more than the limit"},
      {std::uint64_t(1) << 32, 1, 0.05, {}, std::uint64_t(1) << 32, "more than the limit"},
      {10001, 10000, 0.05, {}, 100010000, "more than the limit"},
      {0, 10, 0.05, {}, 0, "empty"},  // D4
      {10, 0, 0.05, {}, 0, "empty"},
      {10, 10, 0.05, {}, 99, "99 cell values for a 10 x 10 grid"},
      {10, 10, 0.0, {}, 100, "resolution"},  // D5
      {10, 10, -0.05, {}, 100, "resolution"},
      {10, 10, 1e-6, {}, 100, "resolution"},  // D6
      {10, 10, NAN, {}, 100, "resolution"},
      {10, 10, 1e9, {}, 100, "resolution"},
      {10, 10, 0.05, {NAN, 0.0, 0.0}, 100, "origin"},  // D4
      {10, 10, 0.05, {0.0, INFINITY, 0.0}, 100, "origin"},
      {10, 10, 0.05, {0.0, 0.0, NAN}, 100, "origin"},
      {10, 10, 0.05, {1e7, 0.0, 0.0}, 100, "origin"},
  };
  for (const auto& c : cases)
  {
    const std::string error = gridGeometryError(c.width, c.height, c.resolution, c.origin, c.data);
    EXPECT_NE(error.find(c.reason), std::string::npos)
        << c.width << " x " << c.height << " at " << c.resolution << ": '" << error << "'";
  }
}

}  // namespace
}  // namespace diff_drive_nav
