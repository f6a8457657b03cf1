#include "diff_drive_nav/core/footprint.h"

#include <algorithm>
#include <cmath>

namespace diff_drive_nav
{
bool discHitsObstacle(const OccupancyGrid& grid, double x, double y, double radius,
                      std::int8_t occupied_threshold)
{
  if (grid.width() == 0 || grid.height() == 0)
    return false;
  // In grid coordinates (cells, rotated into the grid's axes) the disc is still a disc.
  double gx = 0.0, gy = 0.0;
  grid.worldToGrid(x, y, gx, gy);
  const double r = radius / grid.resolution();
  if (!std::isfinite(gx) || !std::isfinite(gy))
    return false;
  const int col_begin = std::max(0, static_cast<int>(std::floor(gx - r)));
  const int col_end = std::min(grid.width() - 1, static_cast<int>(std::floor(gx + r)));
  const int row_begin = std::max(0, static_cast<int>(std::floor(gy - r)));
  const int row_end = std::min(grid.height() - 1, static_cast<int>(std::floor(gy + r)));
  for (int row = row_begin; row <= row_end; ++row)
  {
    for (int col = col_begin; col <= col_end; ++col)
    {
      if (grid.at({col, row}) < occupied_threshold)
        continue;
      // Distance from the centre to the nearest point of the cell square.
      const double dx = std::max({col - gx, 0.0, gx - (col + 1)});
      const double dy = std::max({row - gy, 0.0, gy - (row + 1)});
      const double distance_squared = dx * dx + dy * dy;
      if (distance_squared < r * r || distance_squared == 0.0)
        return true;
    }
  }
  return false;
}

}  // namespace diff_drive_nav
