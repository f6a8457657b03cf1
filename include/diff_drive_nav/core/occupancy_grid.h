/// \file
/// A ROS-free occupancy grid with the layout of nav_msgs/OccupancyGrid: row-major cells, cell
/// (0, 0) at the origin pose (the map's lower-left corner), values -1 (unknown) or 0..100.
#pragma once

#include <cstdint>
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
