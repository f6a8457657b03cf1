#include "diff_drive_nav/core/occupancy_grid.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "diff_drive_nav/core/robot_params.h"
#include "diff_drive_nav/core/validation.h"

namespace diff_drive_nav
{
OccupancyGrid::OccupancyGrid(int width, int height, double resolution, const Pose2D& origin,
                             std::int8_t fill)
    : width_(width), height_(height), resolution_(resolution), origin_(origin)
{
  requireNonNegative("width", width);
  requireNonNegative("height", height);
  requirePositive("resolution", resolution);
  data_.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), fill);
}

std::string gridGeometryError(std::uint64_t width, std::uint64_t height, double resolution,
                              const Pose2D& origin, std::uint64_t data_size)
{
  std::ostringstream why;
  if (width == 0 || height == 0)
    why << width << " x " << height << " cells: the grid is empty";
  else if (width > static_cast<std::uint64_t>(std::numeric_limits<int>::max()) ||
           height > static_cast<std::uint64_t>(std::numeric_limits<int>::max()) ||
           width > kMaxGridCells / height)  // width * height > limit, without overflow
    why << width << " x " << height << " cells: more than the limit of " << kMaxGridCells
        << " cells";
  else if (data_size != width * height)
    why << data_size << " cell values for a " << width << " x " << height << " grid";
  else if (!std::isfinite(resolution) || resolution < kMinGridResolution ||
           resolution > kMaxGridResolution)
    why << "resolution " << resolution << " m/cell: must be within [" << kMinGridResolution << ", "
        << kMaxGridResolution << "]";
  else if (!isFinite(origin))
    why << "origin (" << origin.x << ", " << origin.y << ", yaw " << origin.theta
        << "): must be finite (orientation a valid quaternion)";
  else if (std::abs(origin.x) > kMaxGridOriginDistance ||
           std::abs(origin.y) > kMaxGridOriginDistance)
    why << "origin (" << origin.x << ", " << origin.y << "): farther than "
        << kMaxGridOriginDistance << " m";
  return why.str();
}

void OccupancyGrid::worldToGrid(double x, double y, double& grid_x, double& grid_y) const
{
  // Undo the origin pose: rotate the offset by -yaw, then scale to cells.
  const double dx = x - origin_.x;
  const double dy = y - origin_.y;
  const double c = std::cos(origin_.theta);
  const double s = std::sin(origin_.theta);
  grid_x = (c * dx + s * dy) / resolution_;
  grid_y = (-s * dx + c * dy) / resolution_;
}

bool OccupancyGrid::worldToCell(double x, double y, CellIndex& cell) const
{
  double grid_x = 0.0, grid_y = 0.0;
  worldToGrid(x, y, grid_x, grid_y);
  const CellIndex candidate{static_cast<int>(std::floor(grid_x)),
                            static_cast<int>(std::floor(grid_y))};
  if (!std::isfinite(grid_x) || !std::isfinite(grid_y) || !contains(candidate))
    return false;
  cell = candidate;
  return true;
}

void OccupancyGrid::cellCenter(const CellIndex& cell, double& x, double& y) const
{
  const double gx = (cell.col + 0.5) * resolution_;
  const double gy = (cell.row + 0.5) * resolution_;
  const double c = std::cos(origin_.theta);
  const double s = std::sin(origin_.theta);
  x = origin_.x + c * gx - s * gy;
  y = origin_.y + s * gx + c * gy;
}

}  // namespace diff_drive_nav
