#include "diff_drive_nav/core/distance_field.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "diff_drive_nav/core/inflation.h"
#include "diff_drive_nav/core/robot_params.h"

namespace diff_drive_nav
{
DistanceField::DistanceField(const OccupancyGrid& grid, std::int8_t occupied_threshold,
                             double max_distance)
    : geometry_(0, 0, grid.resolution(), grid.origin()), max_distance_(max_distance)
{
  requirePositive("max_distance", max_distance);
  geometry_ = OccupancyGrid(grid.width(), grid.height(), grid.resolution(), grid.origin());
  geometry_.data().clear();
  geometry_.data().shrink_to_fit();
  const std::size_t cells = grid.data().size();
  std::vector<bool> wall(cells), open(cells);
  for (std::size_t i = 0; i < cells; ++i)
  {
    wall[i] = grid.data()[i] >= occupied_threshold;
    open[i] = !wall[i];
    wall_cells_ += wall[i] ? 1 : 0;
  }
  const std::vector<double> to_wall = squaredDistanceTransform(wall, grid.width(), grid.height());
  const std::vector<double> to_open = squaredDistanceTransform(open, grid.width(), grid.height());
  const double resolution = grid.resolution();
  values_.resize(cells);
  for (std::size_t i = 0; i < cells; ++i)
  {
    // Centre-to-centre distances minus half a cell: the distance to the shared cell boundary.
    // No wall (or no free cell) at all: +inf, clamped below.
    const double d = wall[i] ? -(std::sqrt(to_open[i]) - 0.5) * resolution
                             : (std::sqrt(to_wall[i]) - 0.5) * resolution;
    values_[i] = static_cast<float>(std::clamp(d, -max_distance, max_distance));
  }
}

double DistanceField::evaluate(double x, double y, double& gradient_x, double& gradient_y) const
{
  gradient_x = gradient_y = 0.0;
  const int width = geometry_.width(), height = geometry_.height();
  double gx = 0.0, gy = 0.0;
  geometry_.worldToGrid(x, y, gx, gy);
  // Samples sit at the cell centres; outside the outer ring of centres the field is held flat.
  const double u = gx - 0.5, v = gy - 0.5;
  if (!(u >= 0.0 && v >= 0.0 && u <= width - 1.0 && v <= height - 1.0))
    return max_distance_;
  const int i = std::min(static_cast<int>(u), std::max(0, width - 2));
  const int j = std::min(static_cast<int>(v), std::max(0, height - 2));
  const int i1 = std::min(i + 1, width - 1), j1 = std::min(j + 1, height - 1);
  const double a = u - i, b = v - j;
  const double v00 = cellValue(i, j), v10 = cellValue(i1, j);
  const double v01 = cellValue(i, j1), v11 = cellValue(i1, j1);
  const double value = (1 - b) * ((1 - a) * v00 + a * v10) + b * ((1 - a) * v01 + a * v11);
  // Gradient in the grid's axes [m per cell], then per metre and rotated into the map frame.
  const double du = ((1 - b) * (v10 - v00) + b * (v11 - v01)) / geometry_.resolution();
  const double dv = ((1 - a) * (v01 - v00) + a * (v11 - v10)) / geometry_.resolution();
  const double c = std::cos(geometry_.origin().theta), s = std::sin(geometry_.origin().theta);
  gradient_x = c * du - s * dv;
  gradient_y = s * du + c * dv;
  return value;
}

double DistanceField::value(double x, double y) const
{
  double gx = 0.0, gy = 0.0;
  return evaluate(x, y, gx, gy);
}

}  // namespace diff_drive_nav
