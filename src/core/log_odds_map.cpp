#include "diff_drive_nav/core/log_odds_map.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "diff_drive_nav/core/kinematics.h"
#include "diff_drive_nav/core/robot_params.h"
#include "diff_drive_nav/core/supercover_line.h"
#include "diff_drive_nav/core/validation.h"

namespace diff_drive_nav
{
namespace
{
Eigen::Vector2d transformPoint(const Pose2D& pose, const Eigen::Vector2d& p)
{
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  return {pose.x + c * p.x() - s * p.y(), pose.y + s * p.x() + c * p.y()};
}
}  // namespace

void LogOddsMapParams::validate() const
{
  requirePositive("map_resolution", resolution);
  requirePositive("map_initial_size", initial_size);
  requirePositive("map_grow_margin", grow_margin);
  requirePositive("map_max_size", max_size);
  requireAtLeast("map_max_size", max_size, initial_size, "map_initial_size");
  requireAtMost("map_max_size / map_resolution", max_size / resolution, 20000.0);  // cells
  requirePositive("map_hit_log_odds", hit_log_odds);
  requireBelow("map_miss_log_odds", miss_log_odds, 0.0);
  requireBelow("map_min_log_odds", min_log_odds, 0.0);
  requirePositive("map_max_log_odds", max_log_odds);
  requirePositive("map_occupied_log_odds", occupied_log_odds);
  // Both ends of the clamp must lie beyond the threshold: a cell can then be marked and cleared.
  requireBelow("map_occupied_log_odds", occupied_log_odds, max_log_odds, "map_max_log_odds");
  requireBelow("map_occupied_log_odds", occupied_log_odds, -min_log_odds, "-map_min_log_odds");
}

LogOddsMap::LogOddsMap(const LogOddsMapParams& params) : params_(params)
{
  params_.validate();
}

void LogOddsMap::cover(const Eigen::Vector2d& min, const Eigen::Vector2d& max)
{
  const double r = params_.resolution;
  const int max_cells = static_cast<int>(std::floor(params_.max_size / r));
  double x0, y0, x1, y1;  // wanted bounds [m]
  if (empty())
  {
    const Eigen::Vector2d centre = 0.5 * (min + max);
    const double half = 0.5 * params_.initial_size;
    x0 = std::min(min.x(), centre.x() - half);
    y0 = std::min(min.y(), centre.y() - half);
    x1 = std::max(max.x(), centre.x() + half);
    y1 = std::max(max.y(), centre.y() + half);
    origin_ = Eigen::Vector2d(std::floor(x0 / r) * r, std::floor(y0 / r) * r);
  }
  else
  {
    const double ox = origin_.x(), oy = origin_.y();
    const double ex = ox + width_ * r, ey = oy + height_ * r;
    if (min.x() >= ox && min.y() >= oy && max.x() < ex && max.y() < ey)
      return;
    const double m = params_.grow_margin;
    x0 = min.x() < ox ? min.x() - m : ox;
    y0 = min.y() < oy ? min.y() - m : oy;
    x1 = max.x() >= ex ? max.x() + m : ex;
    y1 = max.y() >= ey ? max.y() + m : ey;
  }
  // New cell bounds relative to the old origin (whole cells, so old cells keep their place).
  int c0 = static_cast<int>(std::floor((x0 - origin_.x()) / r + 1e-9));
  int r0 = static_cast<int>(std::floor((y0 - origin_.y()) / r + 1e-9));
  int c1 = static_cast<int>(std::ceil((x1 - origin_.x()) / r - 1e-9));
  int r1 = static_cast<int>(std::ceil((y1 - origin_.y()) / r - 1e-9));
  if (empty())
  {
    c1 = std::min(c1, c0 + max_cells);
    r1 = std::min(r1, r0 + max_cells);
  }
  else
  {
    // Keep every old cell; share what max_size leaves between the two sides of each axis.
    auto limit = [max_cells](int& lo, int& hi, int old_size)
    {
      const int spare = std::max(0, max_cells - old_size);
      const int below = std::max(0, -lo), above = std::max(0, hi - old_size);
      const int new_below = std::min(below, std::max(spare - above, spare / 2));
      const int new_above = std::min(above, spare - new_below);
      lo = -new_below;
      hi = old_size + new_above;
    };
    limit(c0, c1, width_);
    limit(r0, r1, height_);
  }
  const int new_width = c1 - c0, new_height = r1 - r0;
  const std::size_t new_cells = static_cast<std::size_t>(new_width) * new_height;
  std::vector<float> grown(new_cells, 0.0f);
  std::vector<bool> grown_seen(new_cells, false);
  for (int row = 0; row < height_; ++row)
    for (int col = 0; col < width_; ++col)
    {
      const int nc = col - c0, nr = row - r0;
      if (nc >= 0 && nr >= 0 && nc < new_width && nr < new_height)
      {
        grown[nr * new_width + nc] = log_odds_[row * width_ + col];
        grown_seen[nr * new_width + nc] = seen_[row * width_ + col];
      }
    }
  origin_ += Eigen::Vector2d(c0 * r, r0 * r);
  width_ = new_width;
  height_ = new_height;
  log_odds_.swap(grown);
  seen_.swap(grown_seen);
}

void LogOddsMap::update(int col, int row, double delta)
{
  if (col < 0 || row < 0 || col >= width_ || row >= height_)
    return;
  const std::size_t index = static_cast<std::size_t>(row) * width_ + col;
  float& cell = log_odds_[index];
  cell = static_cast<float>(std::clamp(cell + delta, params_.min_log_odds, params_.max_log_odds));
  seen_[index] = true;
}

bool LogOddsMap::insert(const ScanPoints& scan, const Pose2D& pose)
{
  if (!isFinite(pose))
    return false;
  const Pose2D laser = composePoses(pose, scan.sensor);
  const Eigen::Vector2d origin(laser.x, laser.y);
  std::vector<Eigen::Vector2d> hits, clear;
  Eigen::Vector2d min = origin, max = origin;
  auto place = [&](const std::vector<Eigen::Vector2d>& points, std::vector<Eigen::Vector2d>& out)
  {
    out.reserve(points.size());
    for (const Eigen::Vector2d& p : points)
    {
      if (!p.allFinite())
        continue;
      out.push_back(transformPoint(pose, p));
      min = min.cwiseMin(out.back());
      max = max.cwiseMax(out.back());
    }
  };
  place(scan.hits, hits);
  place(scan.clear, clear);
  cover(min, max);
  const double r = params_.resolution;
  const double ox = (origin.x() - origin_.x()) / r, oy = (origin.y() - origin_.y()) / r;
  auto ray = [&](const Eigen::Vector2d& end, bool hit)
  {
    const double ex = (end.x() - origin_.x()) / r, ey = (end.y() - origin_.y()) / r;
    const int end_col = static_cast<int>(std::floor(ex)),
              end_row = static_cast<int>(std::floor(ey));
    visitSupercoverCells(
        ox, oy, ex, ey,
        [&](const CellIndex& cell)
        {
          if (hit && cell.col == end_col && cell.row == end_row)
            return true;
          if (cell.col < 0 || cell.row < 0 || cell.col >= width_ || cell.row >= height_)
            return true;
          update(cell.col, cell.row, params_.miss_log_odds);
          return true;
        });
    if (hit)
      update(end_col, end_row, params_.hit_log_odds);
  };
  for (const Eigen::Vector2d& end : clear)
    ray(end, false);
  for (const Eigen::Vector2d& end : hits)
    ray(end, true);
  ++scans_;
  return true;
}

OccupancyGrid LogOddsMap::toOccupancyGrid() const
{
  OccupancyGrid grid(width_, height_, params_.resolution, Pose2D{origin_.x(), origin_.y(), 0.0},
                     kUnknownCell);
  for (std::size_t i = 0; i < log_odds_.size(); ++i)
  {
    const double l = log_odds_[i];
    if (l > params_.occupied_log_odds)
      grid.data()[i] = kOccupiedCell;
    else if (l < -params_.occupied_log_odds)
      grid.data()[i] = kFreeCell;
  }
  return grid;
}

OccupancyGrid closeFarSidesOfWalls(const OccupancyGrid& grid, const std::vector<bool>& seen,
                                   std::int8_t occupied_threshold, int depth)
{
  requireAtLeast("depth", depth, 1);
  requireInRange("occupied_threshold", occupied_threshold, 1, 100);
  const int width = grid.width(), height = grid.height();
  if (seen.size() != grid.data().size())
    throw std::invalid_argument("seen has " + std::to_string(seen.size()) + " cells: must have " +
                                std::to_string(grid.data().size()) + " (the grid's)");
  OccupancyGrid closed = grid;
  auto inside = [&](int col, int row)
  { return col >= 0 && row >= 0 && col < width && row < height; };
  auto seenAt = [&](int col, int row) { return seen[static_cast<std::size_t>(row) * width + col]; };
  auto occupied = [&](int col, int row) {
    return inside(col, row) && grid.at({col, row}) >= occupied_threshold;
  };
  auto seenOpen = [&](int col, int row) {
    return inside(col, row) && seenAt(col, row) && grid.at({col, row}) < occupied_threshold;
  };
  constexpr int kStepCol[4] = {1, 0, -1, 0};
  constexpr int kStepRow[4] = {0, 1, 0, -1};
  for (int row = 0; row < height; ++row)
    for (int col = 0; col < width; ++col)
    {
      if (!occupied(col, row))
        continue;
      // A wall cell whose side k a ray has reached: the unseen cells behind it, on the other
      // side, are its far side. (An unseen cell in front of a far wall, between the diverging
      // rays, has no seen open cell beyond the wall: it is left alone.)
      for (int k = 0; k < 4; ++k)
      {
        if (!seenOpen(col + kStepCol[k], row + kStepRow[k]))
          continue;
        for (int step = 1; step <= depth; ++step)
        {
          const int c = col - step * kStepCol[k], r = row - step * kStepRow[k];
          if (!inside(c, r) || seenAt(c, r))
            break;
          closed.set({c, r}, kOccupiedCell);
        }
      }
    }
  return closed;
}

OccupancyGrid closeFarSidesOfWalls(const OccupancyGrid& map, std::int8_t occupied_threshold,
                                   int depth)
{
  std::vector<bool> known(map.data().size());
  for (std::size_t i = 0; i < known.size(); ++i)
    known[i] = map.data()[i] != kUnknownCell;
  return closeFarSidesOfWalls(map, known, occupied_threshold, depth);
}

OccupancyGrid LogOddsMap::toMatchingGrid(int depth) const
{
  return closeFarSidesOfWalls(toOccupancyGrid(), seen_, kOccupiedCell, depth);
}

double LogOddsMap::logOdds(double x, double y) const
{
  const int col = static_cast<int>(std::floor((x - origin_.x()) / params_.resolution));
  const int row = static_cast<int>(std::floor((y - origin_.y()) / params_.resolution));
  if (col < 0 || row < 0 || col >= width_ || row >= height_)
    return 0.0;
  return log_odds_[row * width_ + col];
}

}  // namespace diff_drive_nav
