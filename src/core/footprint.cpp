#include "diff_drive_nav/core/footprint.h"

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
  return visitObstacleCellsNear(grid, gx, gy, r, occupied_threshold,
                                [&](double distance_squared)
                                { return distance_squared < r * r || distance_squared == 0.0; });
}

}  // namespace diff_drive_nav
