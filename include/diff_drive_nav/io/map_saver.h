/// \file
/// Writing an occupancy grid as a map_server map (YAML + PGM), as map_server's map_saver does,
/// so that map_publisher and map_server load it back cell for cell. ROS-free.
#pragma once

#include <string>

#include "diff_drive_nav/core/occupancy_grid.h"

namespace diff_drive_nav
{
/// Pixel values of the written image (map_saver's): free, occupied, unknown.
constexpr int kSavedFreePixel = 254;
constexpr int kSavedOccupiedPixel = 0;
constexpr int kSavedUnknownPixel = 205;

/// Writes `<base>.pgm` (binary 8-bit, top image row = the grid's last row) and `<base>.yaml`
/// (image: the PGM's file name, resolution, origin, negate 0, occupied_thresh 0.65,
/// free_thresh 0.196, mode trinary). Cells >= occupied_threshold become occupied pixels, cells
/// 0..free_threshold free pixels, the others (-1 and in between) unknown: a grid of 100 / 0 /
/// -1 cells loads back unchanged.
/// \param base  Path without extension; its folder must exist
/// \return The YAML's path
/// \throws std::invalid_argument naming the file when it cannot be written, or when the grid
///         is empty
std::string saveMapYaml(const OccupancyGrid& grid, const std::string& base,
                        int occupied_threshold = 65, int free_threshold = 25);

}  // namespace diff_drive_nav
