/// \file
/// Collision of the robot's enclosing circle with the occupied cells of a grid.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "diff_drive_nav/core/occupancy_grid.h"

namespace diff_drive_nav
{
/// Calls visit(distance_squared) for every cell of value >= occupied_threshold in the window
/// of reach cells around the grid point (gx, gy) [cells, finite], with the squared distance
/// [cells^2] from the point to the nearest point of the cell's square; stops as soon as visit
/// returns true. Returns whether it stopped. The one exact point-to-cell rule of the collision
/// model (discHitsObstacle) and of the corner check's clearance (obstacleDistance).
template <typename Visit>
bool visitObstacleCellsNear(const OccupancyGrid& grid, double gx, double gy, double reach,
                            std::int8_t occupied_threshold, Visit visit)
{
  const int col_begin = std::max(0, static_cast<int>(std::floor(gx - reach)));
  const int col_end = std::min(grid.width() - 1, static_cast<int>(std::floor(gx + reach)));
  const int row_begin = std::max(0, static_cast<int>(std::floor(gy - reach)));
  const int row_end = std::min(grid.height() - 1, static_cast<int>(std::floor(gy + reach)));
  for (int row = row_begin; row <= row_end; ++row)
    for (int col = col_begin; col <= col_end; ++col)
    {
      if (grid.at({col, row}) < occupied_threshold)
        continue;
      const double dx = std::max({col - gx, 0.0, gx - (col + 1)});
      const double dy = std::max({row - gy, 0.0, gy - (row + 1)});
      if (visit(dx * dx + dy * dy))
        return true;
    }
  return false;
}

/// True when the disc of the given radius around (x, y) overlaps a cell whose value is
/// >= occupied_threshold. Unknown cells (-1) and the area off the grid are not obstacles.
/// \param grid                The map
/// \param x, y                Centre of the disc in the map frame [m]
/// \param radius              Disc radius [m], >= 0
/// \param occupied_threshold  Cell values >= this are obstacles (1..100)
bool discHitsObstacle(const OccupancyGrid& grid, double x, double y, double radius,
                      std::int8_t occupied_threshold);

}  // namespace diff_drive_nav
