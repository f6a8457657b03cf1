/// \file
/// Collision of the robot's enclosing circle with the occupied cells of a grid.
#pragma once

#include <cstdint>

#include "diff_drive_nav/core/occupancy_grid.h"

namespace diff_drive_nav
{
/// True when the disc of the given radius around (x, y) overlaps a cell whose value is
/// >= occupied_threshold. Unknown cells (-1) and the area off the grid are not obstacles.
/// \param grid                The map
/// \param x, y                Centre of the disc in the map frame [m]
/// \param radius              Disc radius [m], >= 0
/// \param occupied_threshold  Cell values >= this are obstacles (1..100)
bool discHitsObstacle(const OccupancyGrid& grid, double x, double y, double radius,
                      std::int8_t occupied_threshold);

}  // namespace diff_drive_nav
