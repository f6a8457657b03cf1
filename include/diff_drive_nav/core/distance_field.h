/// \file
/// A signed distance field of an occupancy grid, for scan matching: how far a point is from the
/// nearest wall surface, negative inside walls, smooth enough (bilinear) for Gauss-Newton.
#pragma once

#include <cstdint>
#include <vector>

#include "diff_drive_nav/core/occupancy_grid.h"

namespace diff_drive_nav
{
/// Distance to the nearest wall surface, sampled at the cell centres of a grid and interpolated
/// bilinearly between them. Walls are the cells >= occupied_threshold; unknown cells count as
/// free (they hold no surface). At a free cell next to a wall the value is +resolution / 2, at a
/// wall cell next to free space -resolution / 2, so the interpolated zero lies on the cell
/// boundary, where a laser return is (LaserScanner, a real wall face). Values are clamped to
/// [-max_distance, max_distance].
class DistanceField
{
public:
  DistanceField() = default;

  /// \param grid                Any size (an empty grid makes an empty field)
  /// \param occupied_threshold  Cells >= this are walls (1..100)
  /// \param max_distance        Clamp of the field [m], > 0
  /// \throws std::invalid_argument when max_distance is not positive
  DistanceField(const OccupancyGrid& grid, std::int8_t occupied_threshold, double max_distance);

  /// True when the grid had no cell or no wall cell: nothing to match against.
  bool empty() const { return wall_cells_ == 0; }
  int wallCells() const { return wall_cells_; }
  double maxDistance() const { return max_distance_; }
  /// The grid's geometry (its cell values are not kept).
  const OccupancyGrid& geometry() const { return geometry_; }

  /// Signed distance at a map-frame point [m]; max_distance off the grid.
  /// \param gradient_x, gradient_y  Set to its map-frame gradient [m/m] (0 off the grid)
  double evaluate(double x, double y, double& gradient_x, double& gradient_y) const;
  /// Signed distance at a map-frame point [m], without the gradient.
  double value(double x, double y) const;
  /// The field at the centre of a cell [m] (no bounds check).
  float cellValue(int col, int row) const { return values_[row * geometry_.width() + col]; }

private:
  OccupancyGrid geometry_;     ///< Size, resolution, origin (cells unused)
  std::vector<float> values_;  ///< Row-major, at the cell centres [m]
  double max_distance_ = 1.0;
  int wall_cells_ = 0;
};

}  // namespace diff_drive_nav
