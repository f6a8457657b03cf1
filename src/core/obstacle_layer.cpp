#include "diff_drive_nav/core/obstacle_layer.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace diff_drive_nav
{
namespace
{
bool sameGeometry(const OccupancyGrid& a, const OccupancyGrid& b)
{
  return a.width() == b.width() && a.height() == b.height() && a.resolution() == b.resolution();
}
}  // namespace

std::size_t clearSeenThrough(OccupancyGrid& layer, const OccupancyGrid& static_map,
                             const Pose2D& laser, double angle_min, double angle_increment,
                             const std::vector<float>& ranges, double range_min, double range_max,
                             double margin)
{
  if (!sameGeometry(layer, static_map))
    throw std::invalid_argument("clearSeenThrough: the layer and the static map differ in size");
  // Half a cell per step: every cell the beam's centre line crosses is visited.
  const double step = 0.5 * layer.resolution();
  std::size_t cleared = 0;
  for (std::size_t i = 0; i < ranges.size(); ++i)
  {
    const double range = ranges[i];
    if (std::isnan(range) || range < range_min)
      continue;
    const double free_length =
        (std::isinf(range) || range > range_max ? range_max : range) - margin;
    if (free_length <= 0.0)
      continue;
    const double angle = laser.theta + angle_min + angle_increment * static_cast<double>(i);
    const double dx = std::cos(angle), dy = std::sin(angle);
    for (double s = 0.0; s <= free_length; s += step)
    {
      CellIndex cell;
      if (!layer.worldToCell(laser.x + s * dx, laser.y + s * dy, cell))
        break;  // off the grid: the rest of the beam is too
      const std::int8_t static_value = static_map.at(cell);
      if (layer.at(cell) != static_value)
      {
        layer.set(cell, static_value);
        ++cleared;
      }
    }
  }
  return cleared;
}

std::size_t markedCells(const OccupancyGrid& layer, const OccupancyGrid& static_map)
{
  if (!sameGeometry(layer, static_map))
    throw std::invalid_argument("markedCells: the layer and the static map differ in size");
  std::size_t count = 0;
  for (std::size_t i = 0; i < layer.data().size(); ++i)
    count += layer.data()[i] != static_map.data()[i] ? 1 : 0;
  return count;
}

}  // namespace diff_drive_nav
