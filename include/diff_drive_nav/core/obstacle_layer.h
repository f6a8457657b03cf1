/// \file
/// Forgetting obstacles that are gone (issue 15): the cells of the controller's obstacle layer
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
/// margin for a beam without one: +inf, or beyond range_max) and gives each cell it crosses
/// whose value in `layer` differs from `static_map` (a marked obstacle) its static value back.
/// Beams that are NaN or shorter than range_min are skipped (no information).
/// \param layer       The obstacle layer, the same geometry as static_map
/// \param laser       Pose of the laser in the map frame [m, rad]
/// \param margin      Kept before each return [m], >= 0: the obstacle's own cell stays
/// \return The number of cells cleared
std::size_t clearSeenThrough(OccupancyGrid& layer, const OccupancyGrid& static_map,
                             const Pose2D& laser, double angle_min, double angle_increment,
                             const std::vector<float>& ranges, double range_min, double range_max,
                             double margin);

/// Cells whose values differ between the layer and the static map (the marked obstacles).
std::size_t markedCells(const OccupancyGrid& layer, const OccupancyGrid& static_map);

}  // namespace diff_drive_nav
