#include "diff_drive_nav/core/obstacle_layer.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <unordered_set>

#include "diff_drive_nav/core/supercover_line.h"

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
  // The cells within margin of a return of this scan are kept: a beam that grazes an obstacle
  // runs along the cells of its face before it hits it, and must not erase them.
  const int reach = static_cast<int>(std::ceil(margin / layer.resolution()));
  std::unordered_set<int> kept;
  for (std::size_t i = 0; i < ranges.size(); ++i)
  {
    const double range = ranges[i];
    if (!std::isfinite(range) || range < range_min || range > range_max)
      continue;
    const double angle = laser.theta + angle_min + angle_increment * static_cast<double>(i);
    CellIndex hit;
    if (!layer.worldToCell(laser.x + range * std::cos(angle), laser.y + range * std::sin(angle),
                           hit))
      continue;
    for (int row = hit.row - reach; row <= hit.row + reach; ++row)
      for (int col = hit.col - reach; col <= hit.col + reach; ++col)
        if (layer.contains({col, row}))
          kept.insert(layer.index({col, row}));
  }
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
    double x0 = 0.0, y0 = 0.0, x1 = 0.0, y1 = 0.0;
    layer.worldToGrid(laser.x, laser.y, x0, y0);
    layer.worldToGrid(laser.x + free_length * std::cos(angle),
                      laser.y + free_length * std::sin(angle), x1, y1);
    // Every cell the beam touches (a supercover line): none is skipped at a corner.
    visitSupercoverCells(x0, y0, x1, y1,
                         [&](const CellIndex& cell)
                         {
                           if (!layer.contains(cell) || kept.count(layer.index(cell)) > 0)
                             return true;
                           const std::int8_t static_value = static_map.at(cell);
                           if (layer.at(cell) != static_value)
                           {
                             layer.set(cell, static_value);
                             ++cleared;
                           }
                           return true;
                         });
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
