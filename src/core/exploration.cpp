#include "diff_drive_nav/core/exploration.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <stdexcept>

#include "diff_drive_nav/core/corner_check.h"
#include "diff_drive_nav/core/robot_params.h"
#include "diff_drive_nav/core/validation.h"

namespace diff_drive_nav
{
namespace
{
/// Travel between two samples of the path check, in cells: half a cell cannot jump over one.
constexpr double kSampleSpacingInCells = 0.5;

double squaredDistanceToSegment(const Eigen::Vector2d& point, const Eigen::Vector2d& from,
                                const Eigen::Vector2d& to, double& along)
{
  const Eigen::Vector2d edge = to - from;
  const double length2 = edge.squaredNorm();
  along = length2 > 0.0 ? std::clamp((point - from).dot(edge) / length2, 0.0, 1.0) : 0.0;
  return (from + along * edge - point).squaredNorm();
}

bool isKnownFree(std::int8_t value, int occupied_threshold)
{
  return value >= 0 && value < occupied_threshold;
}

Eigen::Vector2d centre(const OccupancyGrid& grid, const CellIndex& cell)
{
  double x = 0.0, y = 0.0;
  grid.cellCenter(cell, x, y);
  return {x, y};
}
}  // namespace

PathBlockage findPathBlockage(const std::vector<Eigen::Vector2d>& path, const Eigen::Vector2d& from,
                              const OccupancyGrid& grid)
{
  PathBlockage result;
  if (path.size() < 2)
    return result;
  // The point of the path nearest to the robot: what lies before it is driven already.
  std::size_t first = 0;
  double first_along = 0.0, best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < path.size(); ++i)
  {
    double along = 0.0;
    const double d2 = squaredDistanceToSegment(from, path[i], path[i + 1], along);
    if (d2 < best)
    {
      best = d2;
      first = i;
      first_along = along;
    }
  }
  const double step = kSampleSpacingInCells * grid.resolution();
  bool leaving = !isFree(grid, from);  // inside the inflation: skip until free space
  for (std::size_t i = first; i + 1 < path.size(); ++i)
  {
    const Eigen::Vector2d a = path[i], b = path[i + 1];
    const double length = (b - a).norm();
    const double start = i == first ? first_along * length : 0.0;
    const int samples = static_cast<int>(std::ceil((length - start) / step));
    for (int k = 0; k <= samples; ++k)
    {
      const double s = std::min(length, start + k * step);
      const Eigen::Vector2d p = length > 0.0 ? Eigen::Vector2d(a + (s / length) * (b - a)) : a;
      const bool free = isFree(grid, p);
      if (leaving)
      {
        leaving = !free;
        continue;
      }
      if (!free)
      {
        result.blocked = true;
        result.segment = i;
        result.point = p;
        return result;
      }
    }
  }
  return result;
}

OccupancyGrid extendToContain(const OccupancyGrid& grid, const std::vector<Eigen::Vector2d>& points,
                              double margin, std::size_t max_cells)
{
  requireNonNegative("margin", margin);
  if (grid.origin().theta != 0.0)
    throw std::invalid_argument("extendToContain: the grid's origin is rotated (theta = " +
                                std::to_string(grid.origin().theta) + " rad)");
  const double r = grid.resolution();
  int min_col = 0, min_row = 0, max_col = grid.width(), max_row = grid.height();  // [min, max)
  for (const Eigen::Vector2d& p : points)
  {
    if (!p.allFinite())
      throw std::invalid_argument("extendToContain: a point is not finite");
    const double gx = (p.x() - grid.origin().x) / r, gy = (p.y() - grid.origin().y) / r;
    const double m = margin / r;
    if (std::abs(gx) > 1e8 || std::abs(gy) > 1e8)
      throw std::invalid_argument("extendToContain: a point is too far from the grid");
    min_col = std::min(min_col, static_cast<int>(std::floor(gx - m)));
    min_row = std::min(min_row, static_cast<int>(std::floor(gy - m)));
    max_col = std::max(max_col, static_cast<int>(std::ceil(gx + m)));
    max_row = std::max(max_row, static_cast<int>(std::ceil(gy + m)));
  }
  if (min_col == 0 && min_row == 0 && max_col == grid.width() && max_row == grid.height())
    return grid;
  const std::size_t width = static_cast<std::size_t>(max_col - min_col);
  const std::size_t height = static_cast<std::size_t>(max_row - min_row);
  if (width * height > max_cells)
    throw std::invalid_argument("extendToContain: the grown grid would have " +
                                std::to_string(width * height) + " cells, more than " +
                                std::to_string(max_cells));
  Pose2D origin = grid.origin();
  origin.x += min_col * r;
  origin.y += min_row * r;
  OccupancyGrid grown(static_cast<int>(width), static_cast<int>(height), r, origin, kUnknownCell);
  for (int row = 0; row < grid.height(); ++row)
    std::copy(grid.data().begin() + static_cast<std::ptrdiff_t>(row) * grid.width(),
              grid.data().begin() + static_cast<std::ptrdiff_t>(row + 1) * grid.width(),
              grown.data().begin() +
                  static_cast<std::ptrdiff_t>(row - min_row) * static_cast<std::ptrdiff_t>(width) -
                  min_col);
  return grown;
}

void FrontierParams::validate() const
{
  requireInRange("occupied_threshold", occupied_threshold, 1, 100);
  requireAtLeast("min_frontier_size", min_frontier_size, 1);
  requireNonNegative("blacklist_radius", blacklist_radius);
}

void ExplorerParams::validate() const
{
  frontier.validate();
  requireNonEmpty("global_frame", global_frame, "a frame");
  requireNonEmpty("robot_frame", robot_frame, "a frame");
  requirePositive("target_clearance", target_clearance);
  requireNonNegative("escape_radius", escape_radius);
  requirePositive("target_reach", target_reach);
  requirePositive("goal_timeout", goal_timeout);
  requirePositive("update_period", update_period);
  requireNonEmpty("inflated_map_topic", inflated_map_topic, "a topic");
  if (save_map)
    requireNonEmpty("save_map_service", save_map_service, "a service when save_map is true");
}

std::vector<Frontier> findFrontiers(const OccupancyGrid& map, const FrontierParams& params)
{
  params.validate();
  const int w = map.width(), h = map.height();
  const auto& data = map.data();
  std::vector<char> is_frontier(data.size(), 0);
  for (int row = 0; row < h; ++row)
    for (int col = 0; col < w; ++col)
    {
      if (!isKnownFree(data[row * w + col], params.occupied_threshold))
        continue;
      const bool touches_unknown = (col > 0 && data[row * w + col - 1] < 0) ||
                                   (col + 1 < w && data[row * w + col + 1] < 0) ||
                                   (row > 0 && data[(row - 1) * w + col] < 0) ||
                                   (row + 1 < h && data[(row + 1) * w + col] < 0);
      is_frontier[row * w + col] = touches_unknown ? 1 : 0;
    }
  std::vector<Frontier> frontiers;
  std::vector<char> visited(data.size(), 0);
  std::vector<CellIndex> stack;
  for (int row = 0; row < h; ++row)
    for (int col = 0; col < w; ++col)
    {
      if (!is_frontier[row * w + col] || visited[row * w + col])
        continue;
      Frontier frontier;
      visited[row * w + col] = 1;
      stack.push_back({col, row});
      while (!stack.empty())
      {
        const CellIndex cell = stack.back();
        stack.pop_back();
        frontier.cells.push_back(cell);
        for (int dr = -1; dr <= 1; ++dr)
          for (int dc = -1; dc <= 1; ++dc)
          {
            const CellIndex next{cell.col + dc, cell.row + dr};
            if (!map.contains(next))
              continue;
            const int i = map.index(next);
            if (is_frontier[i] && !visited[i])
            {
              visited[i] = 1;
              stack.push_back(next);
            }
          }
      }
      if (static_cast<int>(frontier.cells.size()) < params.min_frontier_size)
        continue;
      for (const CellIndex& cell : frontier.cells)
        frontier.centroid += centre(map, cell);
      frontier.centroid /= static_cast<double>(frontier.cells.size());
      frontiers.push_back(std::move(frontier));
    }
  std::stable_sort(frontiers.begin(), frontiers.end(),
                   [](const Frontier& a, const Frontier& b)
                   { return a.cells.size() > b.cells.size(); });
  return frontiers;
}

std::vector<double> reachableDistances(const OccupancyGrid& inflated, const Eigen::Vector2d& from,
                                       double escape_radius, const OccupancyGrid* known)
{
  if (known && known->data().size() != inflated.data().size())
    throw std::invalid_argument("reachableDistances: the known map has " +
                                std::to_string(known->data().size()) + " cells, the inflated " +
                                std::to_string(inflated.data().size()));
  const int w = inflated.width(), h = inflated.height();
  std::vector<double> distance(inflated.data().size(), -1.0);
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
  const double r = inflated.resolution();
  auto freeCell = [&](int i)
  {
    const std::int8_t v = inflated.data()[i];
    return v >= kFreeCell && v <= kMaxFreeCellValue && (!known || known->data()[i] >= 0);
  };
  CellIndex start;
  if (inflated.worldToCell(from.x(), from.y(), start) && freeCell(inflated.index(start)))
  {
    distance[inflated.index(start)] = 0.0;
    queue.push({0.0, inflated.index(start)});
  }
  else
  {
    // In the inflation (or off the grid): the free cells around, as the planner leaves it.
    const int reach = static_cast<int>(std::ceil(escape_radius / r));
    double gx = 0.0, gy = 0.0;
    inflated.worldToGrid(from.x(), from.y(), gx, gy);
    const int c0 = static_cast<int>(std::floor(gx)), r0 = static_cast<int>(std::floor(gy));
    for (int row = r0 - reach; row <= r0 + reach; ++row)
      for (int col = c0 - reach; col <= c0 + reach; ++col)
      {
        const CellIndex cell{col, row};
        if (!inflated.contains(cell) || !freeCell(inflated.index(cell)))
          continue;
        const double d = (centre(inflated, cell) - from).norm();
        if (d <= escape_radius)
        {
          distance[inflated.index(cell)] = d;
          queue.push({d, inflated.index(cell)});
        }
      }
  }
  const double diagonal = std::sqrt(2.0) * r;
  while (!queue.empty())
  {
    const auto [d, i] = queue.top();
    queue.pop();
    if (d > distance[i])
      continue;
    const int col = i % w, row = i / w;
    for (int dr = -1; dr <= 1; ++dr)
      for (int dc = -1; dc <= 1; ++dc)
      {
        if (dr == 0 && dc == 0)
          continue;
        const int nc = col + dc, nr = row + dr;
        if (nc < 0 || nr < 0 || nc >= w || nr >= h)
          continue;
        const int j = nr * w + nc;
        if (!freeCell(j))
          continue;
        // A diagonal step needs both cells beside it free: no cutting of wall corners.
        if (dr != 0 && dc != 0 && (!freeCell(row * w + nc) || !freeCell(nr * w + col)))
          continue;
        const double next = d + (dr != 0 && dc != 0 ? diagonal : r);
        if (distance[j] < 0.0 || next < distance[j])
        {
          distance[j] = next;
          queue.push({next, j});
        }
      }
  }
  return distance;
}

std::optional<FrontierTarget> chooseFrontier(const std::vector<Frontier>& frontiers,
                                             const OccupancyGrid& inflated,
                                             const std::vector<double>& distances,
                                             const std::vector<Eigen::Vector2d>& blacklist,
                                             const FrontierParams& params,
                                             const OccupancyGrid* clear, double approach)
{
  if (distances.size() != inflated.data().size())
    throw std::invalid_argument("chooseFrontier: " + std::to_string(distances.size()) +
                                " distances for a grid of " +
                                std::to_string(inflated.data().size()) + " cells");
  if (clear && clear->data().size() != inflated.data().size())
    throw std::invalid_argument("chooseFrontier: the clear map has " +
                                std::to_string(clear->data().size()) + " cells, the inflated " +
                                std::to_string(inflated.data().size()));
  requireNonNegative("approach", approach);
  std::optional<FrontierTarget> best;
  const double r2 = params.blacklist_radius * params.blacklist_radius;
  const int reach = clear ? static_cast<int>(std::ceil(approach / inflated.resolution())) : 0;
  const double approach2 = approach * approach;
  for (std::size_t f = 0; f < frontiers.size(); ++f)
    for (const CellIndex& cell : frontiers[f].cells)
    {
      if (!inflated.contains(cell))
        continue;
      const Eigen::Vector2d p = centre(inflated, cell);
      if (!clear)
      {
        const double d = distances[inflated.index(cell)];
        if (d < 0.0 || (best && d >= best->distance))
          continue;
        const bool banned = std::any_of(blacklist.begin(), blacklist.end(),
                                        [&](const auto& b) { return (b - p).squaredNorm() <= r2; });
        if (!banned)
          best = FrontierTarget{f, p, d, p};
        continue;
      }
      const bool banned = std::any_of(blacklist.begin(), blacklist.end(),
                                      [&](const auto& b) { return (b - p).squaredNorm() <= r2; });
      if (banned)
        continue;
      for (int row = cell.row - reach; row <= cell.row + reach; ++row)
        for (int col = cell.col - reach; col <= cell.col + reach; ++col)
        {
          const CellIndex near{col, row};
          if (!inflated.contains(near))
            continue;
          const int i = inflated.index(near);
          const double d = distances[i];
          if (d < 0.0 || (best && d >= best->distance))
            continue;
          const Eigen::Vector2d q = centre(inflated, near);
          if ((q - p).squaredNorm() <= approach2 && isFree(*clear, q))
            best = FrontierTarget{f, q, d, p};
        }
    }
  return best;
}

double approachRadius(double clearance, double resolution)
{
  requireNonNegative("clearance", clearance);
  requirePositive("resolution", resolution);
  return clearance + 1.5 * resolution;
}

bool frontierNear(const std::vector<Frontier>& frontiers, const OccupancyGrid& map,
                  const Eigen::Vector2d& point, double radius)
{
  const double r2 = radius * radius;
  for (const Frontier& frontier : frontiers)
    for (const CellIndex& cell : frontier.cells)
      if ((centre(map, cell) - point).squaredNorm() <= r2)
        return true;
  return false;
}

}  // namespace diff_drive_nav
