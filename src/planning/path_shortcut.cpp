#include "diff_drive_nav/planning/path_shortcut.h"

#include <algorithm>
#include <cmath>

#include "roadmap.h"  // distance

namespace diff_drive_nav
{
namespace
{
/// shortcutPath's backward scan below the first hidden galloping probe, checks at most.
constexpr std::size_t kShortcutScan = 32;
}  // namespace

double polylineLength(const std::vector<Point2D>& path)
{
  // distance, not std::hypot: std::hypot cost 7 % of a 1-cell maze's query (the simplification
  // measures every candidate path).
  double length = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i)
    length += distance(path[i - 1], path[i]);
  return length;
}

std::vector<Point2D> shortcutPath(const std::vector<Point2D>& path, const SegmentCheck& is_free)
{
  if (path.size() <= 2)
    return path;
  std::vector<Point2D> result{path.front()};
  std::size_t from = 0;
  const std::size_t last = path.size() - 1;
  while (from < last)
  {
    // The next point is always reachable (it is the input's own segment). Galloping: the
    // farthest visible of from + 2, + 4, + 8, ..., then back from the first hidden one down to
    // it (at most kShortcutScan checks): linear in the path on long winding paths, where a
    // scan from the end would check every pair.
    std::size_t to = from + 1;
    std::size_t probe = from + 2;
    while (probe <= last && is_free(path[from], path[probe]))
    {
      to = probe;
      probe = from + 2 * (probe - from);
    }
    if (probe > last && to < last && is_free(path[from], path[last]))
      to = last;
    else
    {
      const std::size_t hidden = std::min(probe, last + 1);
      std::size_t scans = 0;
      for (std::size_t k = hidden - 1; k > to && scans < kShortcutScan; --k, ++scans)
        if (is_free(path[from], path[k]))
        {
          to = k;
          break;
        }
    }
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
std::vector<Point2D> cutCorners(
    const std::vector<Point2D>& path, const SegmentCheck& is_free,
    const std::function<bool(const Point2D&, const Point2D&, const Point2D&)>& is_tight)
{
  std::vector<Point2D> cut{path.front()};
  for (std::size_t i = 1; i + 1 < path.size(); ++i)
  {
    if (is_tight && is_tight(path[i - 1], path[i], path[i + 1]))
    {
      cut.push_back(path[i]);
      continue;
    }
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

std::vector<Point2D> simplifyPath(
    const std::vector<Point2D>& path, const SegmentCheck& is_free, int max_rounds,
    double relative_tolerance,
    const std::function<bool(const Point2D&, const Point2D&, const Point2D&)>& is_tight)
{
  std::vector<Point2D> current = shortcutPath(extendWhileVisible(path, is_free), is_free);
  double length = polylineLength(current);
  for (int round = 0; round < max_rounds && current.size() > 2; ++round)
  {
    std::vector<Point2D> candidate =
        extendWhileVisible(cutCorners(current, is_free, is_tight), is_free);
    const double candidate_length = polylineLength(candidate);
    const bool gained_enough = length - candidate_length > relative_tolerance * length;
    current = std::move(candidate);
    length = candidate_length;
    if (!gained_enough)
      break;
  }
  return current;
}

namespace
{
/// Where the line through a -> b, continued beyond b, meets the line through d -> c continued
/// beyond c; false when they are parallel or meet behind b or c.
bool tangentCorner(const Point2D& a, const Point2D& b, const Point2D& c, const Point2D& d,
                   Point2D& corner)
{
  const double ux = b.x - a.x, uy = b.y - a.y;  // direction into b
  const double vx = c.x - d.x, vy = c.y - d.y;  // direction into c
  const double cross = ux * vy - uy * vx;
  if (std::abs(cross) < 1e-12 * (ux * ux + uy * uy + vx * vx + vy * vy))
    return false;
  // b + s u = c + t v
  const double s = ((c.x - b.x) * vy - (c.y - b.y) * vx) / cross;
  const double t = ((c.x - b.x) * uy - (c.y - b.y) * ux) / cross;
  if (s < 0.0 || t < 0.0)
    return false;
  corner = {b.x + s * ux, b.y + s * uy};
  return true;
}
}  // namespace

std::vector<Point2D> mergeCloseVertices(const std::vector<Point2D>& path, double min_spacing,
                                        const SegmentCheck& is_free)
{
  std::vector<Point2D> current = path;
  bool merged = true;
  while (merged && current.size() > 3)
  {
    merged = false;
    std::vector<Point2D> next{current.front()};
    std::size_t i = 1;
    for (; i + 2 < current.size(); ++i)
    {
      // Inner neighbours b, c closer than min_spacing become the corner where the lines of
      // their outer segments meet, when both new segments are free.
      const Point2D& a = next.back();
      const Point2D& b = current[i];
      const Point2D& c = current[i + 1];
      const Point2D& d = current[i + 2];
      Point2D corner;
      if (distance(b, c) < min_spacing && tangentCorner(a, b, c, d, corner) &&
          distance(corner, b) < min_spacing && distance(corner, c) < min_spacing &&
          is_free(a, corner) && is_free(corner, d))
      {
        next.push_back(corner);
        ++i;  // c is replaced too
        merged = true;
        continue;
      }
      next.push_back(b);
    }
    for (; i < current.size(); ++i)
      next.push_back(current[i]);
    current = std::move(next);
  }
  return current;
}

}  // namespace diff_drive_nav
