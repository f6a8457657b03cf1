#include "diff_drive_nav/core/laser_scanner.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "diff_drive_nav/core/validation.h"

namespace diff_drive_nav
{
namespace
{
constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr double kTwoPi = 2.0 * M_PI;
/// A field of view this close to 2 pi counts as a full circle [rad].
constexpr double kFullCircleSlack = 1e-9;

bool isWall(const OccupancyGrid& grid, const CellIndex& cell, std::int8_t occupied_threshold)
{
  return grid.contains(cell) && grid.at(cell) >= occupied_threshold;
}

/// Per axis of the walk: the cell step, the ray length to the next grid line, and between lines.
struct AxisWalk
{
  int step = 0;
  double next = kInfinity;     ///< [m]
  double spacing = kInfinity;  ///< [m]
};

AxisWalk startAxis(double position, double direction, double resolution)
{
  AxisWalk walk;
  if (direction == 0.0)
    return walk;
  const double cell = std::floor(position);
  walk.step = direction > 0.0 ? 1 : -1;
  const double to_line = direction > 0.0 ? cell + 1.0 - position : position - cell;  // [cells]
  walk.spacing = resolution / std::abs(direction);
  walk.next = to_line * walk.spacing;
  return walk;
}
}  // namespace

double LaserScanParams::angleMin() const
{
  return -fov / 2.0;
}

double LaserScanParams::angleIncrement() const
{
  const bool full_circle = fov >= kTwoPi - kFullCircleSlack;
  return full_circle ? fov / num_beams : fov / (num_beams - 1);
}

void LaserScanParams::validate() const
{
  requirePositive("laser_fov", fov);
  requireAtMost("laser_fov", fov, kTwoPi + kFullCircleSlack, "2 pi");
  requireAtLeast("laser_num_beams", num_beams, 2);
  requireNonNegative("laser_range_min", range_min);
  requirePositive("laser_range_max", range_max);
  requireAbove("laser_range_max", range_max, range_min, "laser_range_min");
  requireNonNegative("laser_range_noise", range_noise);
  requirePositive("laser_rate", rate);
}

double castRay(const OccupancyGrid& grid, std::int8_t occupied_threshold, double x, double y,
               double angle, double max_range)
{
  double gx = 0.0, gy = 0.0;
  grid.worldToGrid(x, y, gx, gy);
  if (!std::isfinite(gx) || !std::isfinite(gy) || !std::isfinite(angle))
    return kInfinity;
  // Beyond the farthest grid corner the ray cannot meet a cell: bounds an unlimited ray.
  const double far_x = std::max(std::abs(gx), std::abs(gx - grid.width()));
  const double far_y = std::max(std::abs(gy), std::abs(gy - grid.height()));
  max_range = std::min(max_range, std::hypot(far_x, far_y) * grid.resolution());
  CellIndex cell{static_cast<int>(std::floor(gx)), static_cast<int>(std::floor(gy))};
  if (isWall(grid, cell, occupied_threshold))
    return 0.0;
  const double direction = angle - grid.origin().theta;  // in the grid's axes
  AxisWalk along_x = startAxis(gx, std::cos(direction), grid.resolution());
  AxisWalk along_y = startAxis(gy, std::sin(direction), grid.resolution());
  // Every step enters the neighbour through the nearer grid line; the ray length at that line
  // is the distance to the entered cell's boundary.
  while (true)
  {
    double entered_at = 0.0;
    if (along_x.next < along_y.next)
    {
      entered_at = along_x.next;
      cell.col += along_x.step;
      along_x.next += along_x.spacing;
    }
    else
    {
      entered_at = along_y.next;
      cell.row += along_y.step;
      along_y.next += along_y.spacing;
    }
    if (entered_at > max_range)
      return kInfinity;
    if (isWall(grid, cell, occupied_threshold))
      return entered_at;
  }
}

LaserScanner::LaserScanner(const LaserScanParams& params, unsigned seed)
    : params_(params), random_(seed)
{
  params_.validate();
}

std::vector<float> LaserScanner::scan(const Pose2D& laser, const OccupancyGrid* map,
                                      std::int8_t occupied_threshold, const ObstacleSet& obstacles)
{
  std::vector<float> ranges(static_cast<std::size_t>(params_.num_beams));
  const double increment = params_.angleIncrement();
  for (int beam = 0; beam < params_.num_beams; ++beam)
  {
    const double angle = laser.theta + params_.angleMin() + beam * increment;
    double range = obstacles.rayDistance(laser.x, laser.y, angle);
    if (map)
      range = std::min(range, castRay(*map, occupied_threshold, laser.x, laser.y, angle,
                                      std::min(range, params_.range_max)));
    if (range > params_.range_max)
    {
      ranges[beam] = std::numeric_limits<float>::infinity();
      continue;
    }
    range += params_.range_noise * gaussian_(random_);
    ranges[beam] = static_cast<float>(std::clamp(range, params_.range_min, params_.range_max));
  }
  return ranges;
}

}  // namespace diff_drive_nav
