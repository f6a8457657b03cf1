/// \file
/// Forgetting obstacles that are gone: the cells of the controller's obstacle layer
/// (/obstacle_map: the static map plus the cells markPoints marked) that a later scan sees
/// through get their static value back. ROS-free.
#pragma once

#include <cstddef>
#include <vector>

#include "diff_drive_nav/core/occupancy_grid.h"
#include "diff_drive_nav/core/types.h"

namespace diff_drive_nav
{
/// Walks every beam of a scan from the laser to `margin` before its return (to range_max -
/// margin for a beam without one: +inf, or beyond range_max) and gives each cell it touches
/// (supercover line: a beam along a grid line touches the cells on both sides)
/// whose value in `layer` differs from `static_map` (a marked obstacle) its static value back.
/// Cells within `margin` (in cells, rounded up, a square) of any return of the same scan are
/// kept: a beam grazing an obstacle crosses the cells of its face before it hits it.
/// Beams that are NaN or shorter than range_min are skipped (no information).
/// \param layer       The obstacle layer, the same geometry as static_map
/// \param laser       Pose of the laser in the map frame [m, rad]
/// \param margin      Kept before and around each return [m], >= 0: the obstacle's cells stay
/// \return The number of cells cleared
std::size_t clearSeenThrough(OccupancyGrid& layer, const OccupancyGrid& static_map,
                             const Pose2D& laser, double angle_min, double angle_increment,
                             const std::vector<float>& ranges, double range_min, double range_max,
                             double margin);

/// Cells whose values differ between the layer and the static map (the marked obstacles).
std::size_t markedCells(const OccupancyGrid& layer, const OccupancyGrid& static_map);

}  // namespace diff_drive_nav
