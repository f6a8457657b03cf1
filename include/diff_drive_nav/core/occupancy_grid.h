/// \file
/// A ROS-free occupancy grid with the layout of nav_msgs/OccupancyGrid: row-major cells, cell
/// (0, 0) at the origin pose (the map's lower-left corner), values -1 (unknown) or 0..100.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "diff_drive_nav/core/types.h"

namespace diff_drive_nav
{
/// Index of one cell: column (along the grid's x) and row (along its y).
struct CellIndex
{
  int col = 0;
  int row = 0;
};

/// Cell values as in nav_msgs/OccupancyGrid.
constexpr std::int8_t kUnknownCell = -1;
constexpr std::int8_t kFreeCell = 0;
constexpr std::int8_t kOccupiedCell = 100;

/// Limits of a grid taken from outside (a /map message): bigger or finer grids are refused
/// before anything is allocated (docs/robustness.md).
/// At most 10^8 cells (100 MB as int8, e.g. 10000 x 10000).
constexpr std::uint64_t kMaxGridCells = 100000000;
/// Finest resolution [m/cell]: the simulator's collision check visits (robot_radius /
/// resolution)^2 cells per physics step, and a beam range_max / resolution cells; at 1 mm that
/// is ~10^5 cells per step for a 0.2 m robot, already beyond real time.
constexpr double kMinGridResolution = 0.005;
/// Coarsest resolution [m/cell]: one cell bigger than any room is no map.
constexpr double kMaxGridResolution = 100.0;
/// Largest |coordinate| of the origin [m]: beyond it float cell coordinates lose the cell.
constexpr double kMaxGridOriginDistance = 1e6;

/// Why a grid of this geometry and data length is refused, or "" when it is acceptable.
/// Sizes are checked in 64 bits against data_size and kMaxGridCells before any allocation.
/// \param width, height  Cells (message fields, unsigned 32 bit)
/// \param resolution     [m/cell], in [kMinGridResolution, kMaxGridResolution]
/// \param origin         Lower-left corner; finite, within kMaxGridOriginDistance
/// \param data_size      Number of cell values given
std::string gridGeometryError(std::uint64_t width, std::uint64_t height, double resolution,
                              const Pose2D& origin, std::uint64_t data_size);

/// A 2D occupancy grid. Row 0 is the bottom row (lowest y), as in nav_msgs/OccupancyGrid
/// (a map image's top row therefore becomes the last row).
class OccupancyGrid
{
public:
  OccupancyGrid() = default;

  /// A grid of the given size with every cell set to fill.
  /// \param width       Number of columns, >= 0
  /// \param height      Number of rows, >= 0
  /// \param resolution  Cell edge length [m/cell], > 0
  /// \param origin      Pose of the lower-left corner of cell (0, 0) in the map frame [m, rad]
  /// \param fill        Initial value of every cell
  OccupancyGrid(int width, int height, double resolution, const Pose2D& origin,
                std::int8_t fill = kFreeCell);

  int width() const { return width_; }
  int height() const { return height_; }
  double resolution() const { return resolution_; }  ///< [m/cell]
  const Pose2D& origin() const { return origin_; }   ///< Lower-left corner of cell (0, 0)

  /// Row-major cell values, index = row * width + col.
  const std::vector<std::int8_t>& data() const { return data_; }
  std::vector<std::int8_t>& data() { return data_; }

  bool contains(const CellIndex& cell) const
  {
    return cell.col >= 0 && cell.row >= 0 && cell.col < width_ && cell.row < height_;
  }
  int index(const CellIndex& cell) const { return cell.row * width_ + cell.col; }
  std::int8_t at(const CellIndex& cell) const { return data_[index(cell)]; }
  void set(const CellIndex& cell, std::int8_t value) { data_[index(cell)] = value; }

  /// Grid coordinates of a map-frame point, in cells (continuous: the corner of cell (0, 0) is
  /// (0, 0), its centre (0.5, 0.5)).
  /// \param x, y  Point in the map frame [m]
  void worldToGrid(double x, double y, double& grid_x, double& grid_y) const;

  /// The cell holding a map-frame point; false (cell untouched) when it is off the grid.
  bool worldToCell(double x, double y, CellIndex& cell) const;

  /// Map-frame centre of a cell [m].
  void cellCenter(const CellIndex& cell, double& x, double& y) const;

private:
  int width_ = 0;
  int height_ = 0;
  double resolution_ = 1.0;
  Pose2D origin_;
  std::vector<std::int8_t> data_;
};

}  // namespace diff_drive_nav
