#include <gtest/gtest.h>

#include <cmath>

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

}  // namespace
}  // namespace diff_drive_nav
