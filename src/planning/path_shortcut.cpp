#include "diff_drive_nav/planning/path_shortcut.h"

#include <cmath>

namespace diff_drive_nav
{
double polylineLength(const std::vector<Point2D>& path)
{
  double length = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i)
    length += std::hypot(path[i].x - path[i - 1].x, path[i].y - path[i - 1].y);
  return length;
}

std::vector<Point2D> shortcutPath(const std::vector<Point2D>& path, const SegmentCheck& is_free)
{
  if (path.size() <= 2)
    return path;
  std::vector<Point2D> result{path.front()};
  std::size_t from = 0;
  while (from + 1 < path.size())
  {
    // The next point is always reachable (it is the input's own segment); look further first.
    std::size_t to = path.size() - 1;
    while (to > from + 1 && !is_free(path[from], path[to]))
      --to;
    result.push_back(path[to]);
    from = to;
  }
  return result;
}

std::vector<Point2D> extendWhileVisible(const std::vector<Point2D>& path,
                                        const SegmentCheck& is_free)
{
  if (path.size() <= 2)
    return path;
  std::vector<Point2D> result{path.front()};
  std::size_t from = 0;
  while (from + 1 < path.size())
  {
    std::size_t to = from + 1;
    while (to + 1 < path.size() && is_free(path[from], path[to + 1]))
      ++to;
    result.push_back(path[to]);
    from = to;
  }
  return result;
}

namespace
{
/// Fractions of its two segments by which a corner is cut, largest first.
constexpr double kLargestCornerCut = 0.5;
constexpr int kCornerCutHalvings = 10;

Point2D towards(const Point2D& from, const Point2D& to, double fraction)
{
  return {from.x + fraction * (to.x - from.x), from.y + fraction * (to.y - from.y)};
}

/// Replaces each inner vertex v (neighbours a, b) by the two points v + t (a - v) and
/// v + t (b - v) for the largest t = 1/2, 1/4, ... whose chord is free. t <= 1/2 keeps the
/// cuts of neighbouring corners apart, so every new segment is either a checked chord or a
/// piece of an old segment.
std::vector<Point2D> cutCorners(const std::vector<Point2D>& path, const SegmentCheck& is_free)
{
  std::vector<Point2D> cut{path.front()};
  for (std::size_t i = 1; i + 1 < path.size(); ++i)
  {
    bool was_cut = false;
    double fraction = kLargestCornerCut;
    for (int halving = 0; halving < kCornerCutHalvings && !was_cut; ++halving, fraction *= 0.5)
    {
      const Point2D enter = towards(path[i], path[i - 1], fraction);
      const Point2D leave = towards(path[i], path[i + 1], fraction);
      if (is_free(enter, leave))
      {
        cut.push_back(enter);
        cut.push_back(leave);
        was_cut = true;
      }
    }
    if (!was_cut)
      cut.push_back(path[i]);
  }
  cut.push_back(path.back());
  return cut;
}
}  // namespace

std::vector<Point2D> simplifyPath(const std::vector<Point2D>& path, const SegmentCheck& is_free,
                                  int max_rounds, double relative_tolerance)
{
  std::vector<Point2D> current = shortcutPath(extendWhileVisible(path, is_free), is_free);
  double length = polylineLength(current);
  for (int round = 0; round < max_rounds && current.size() > 2; ++round)
  {
    std::vector<Point2D> candidate = extendWhileVisible(cutCorners(current, is_free), is_free);
    const double candidate_length = polylineLength(candidate);
    const bool gained_enough = length - candidate_length > relative_tolerance * length;
    current = std::move(candidate);
    length = candidate_length;
    if (!gained_enough)
      break;
  }
  return current;
}

}  // namespace diff_drive_nav
