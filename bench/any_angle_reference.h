/// \file
/// The exact any-angle optimum of a point robot on a grid, the reference of bench_planner and of
/// the planner's tests: the shortest path in the visibility graph of the convex obstacle corners
/// (cell corners with exactly one blocked cell among their four; shortest paths bend nowhere
/// else). Obstacle cells are closed unit squares, the outside of the map counts as obstacle, and
/// the package's rule holds: two blocked cells that touch only at a corner let no path through
/// there (Anya lets it slip between them). A path may graze obstacles (the optimum is an
/// infimum: the planner's paths keep a clearance > 0 and are never shorter).
/// Coordinates are grid coordinates [cells]: cell (c, r) is the square [c, c + 1] x [r, r + 1].
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <queue>
#include <utility>
#include <vector>

#include "diff_drive_nav/core/occupancy_grid.h"
#include "diff_drive_nav/planning/prm_planner.h"

namespace diff_drive_nav
{
class AnyAngleReference
{
public:
  /// Blocked cells: value >= occupied_threshold, or unknown (< 0) unless allow_unknown.
  explicit AnyAngleReference(const OccupancyGrid& grid, int occupied_threshold = 65,
                             bool allow_unknown = false)
      : width_(grid.width()), height_(grid.height())
  {
    blocked_.resize(static_cast<std::size_t>(width_) * height_);
    for (int r = 0; r < height_; ++r)
      for (int c = 0; c < width_; ++c)
      {
        const int v = grid.at({c, r});
        blocked_[r * width_ + c] = v >= occupied_threshold || (v < 0 && !allow_unknown);
      }
    buckets_per_row_ = width_ / kBucket + 1;
    buckets_.resize(static_cast<std::size_t>(buckets_per_row_) * (height_ / kBucket + 1));
    for (int j = 1; j < height_; ++j)
      for (int i = 1; i < width_; ++i)
      {
        // The four cells around corner (i, j): exactly one blocked one makes a convex corner.
        int count = 0, qx = 0, qy = 0;
        for (int k = 0; k < 4; ++k)
        {
          const int c = i - 1 + (k & 1), r = j - 1 + (k >> 1);
          if (blocked(c, r))
          {
            ++count;
            qx = (k & 1) ? 1 : -1;
            qy = (k >> 1) ? 1 : -1;
          }
        }
        if (count != 1)
          continue;
        buckets_[bucketOf(i, j)].push_back(static_cast<int>(corners_.size()));
        corners_.push_back({{static_cast<double>(i), static_cast<double>(j)}, qx, qy});
      }
  }

  std::size_t cornerCount() const { return corners_.size(); }

  /// True when the cell is an obstacle (off the map included).
  bool blocked(int col, int row) const
  {
    return col < 0 || row < 0 || col >= width_ || row >= height_ || blocked_[row * width_ + col];
  }

  /// True when the closed segment is a limit of free paths: it enters no blocked cell, runs along
  /// no edge between two blocked cells and passes no corner between two diagonal blocked cells.
  bool lineOfSight(const Point2D& a, const Point2D& b) const
  {
    if (a.y == b.y && a.y == std::floor(a.y))
      return alongGridLine(a.x, b.x, static_cast<int>(a.y), false);
    if (a.x == b.x && a.x == std::floor(a.x))
      return alongGridLine(a.y, b.y, static_cast<int>(a.x), true);
    const double dx = b.x - a.x, dy = b.y - a.y;
    const int sx = dx > 0 ? 1 : (dx < 0 ? -1 : 0), sy = dy > 0 ? 1 : (dy < 0 ? -1 : 0);
    // The next vertical (x = integer) and horizontal (y = integer) line crossed, strictly after a.
    double next_x = sx > 0 ? std::floor(a.x) + 1 : std::ceil(a.x) - 1;
    double next_y = sy > 0 ? std::floor(a.y) + 1 : std::ceil(a.y) - 1;
    const auto tAtX = [&](double x) { return sx == 0 ? 2.0 : (x - a.x) / dx; };
    const auto tAtY = [&](double y) { return sy == 0 ? 2.0 : (y - a.y) / dy; };
    double t = 0.0;
    while (t < 1.0)
    {
      double tx = tAtX(next_x), ty = tAtY(next_y);
      const double t_next = std::min({tx, ty, 1.0});
      // The open piece (t, t_next) lies inside one cell.
      const double mid = 0.5 * (t + t_next);
      if (blocked(static_cast<int>(std::floor(a.x + mid * dx)),
                  static_cast<int>(std::floor(a.y + mid * dy))))
        return false;
      if (t_next >= 1.0)
        return true;
      const bool at_x = std::abs(tx - t_next) <= kSameT, at_y = std::abs(ty - t_next) <= kSameT;
      if (at_x && at_y)
      {
        // Through the corner (next_x, next_y) from one cell to the opposite one: the two others
        // must not both be blocked.
        const int i = static_cast<int>(next_x), j = static_cast<int>(next_y);
        const int other1_c = sx > 0 ? i : i - 1, other1_r = sy > 0 ? j - 1 : j;
        const int other2_c = sx > 0 ? i - 1 : i, other2_r = sy > 0 ? j : j - 1;
        if (blocked(other1_c, other1_r) && blocked(other2_c, other2_r))
          return false;
      }
      if (at_x)
        next_x += sx;
      if (at_y)
        next_y += sy;
      t = t_next;
    }
    return true;
  }

  /// The length of the shortest admissible path from a to b [cells], infinity when there is
  /// none shorter than upper_bound (pass a known path's length, or infinity). Exact A* on the
  /// visibility graph: corners are only entered along lines tangent to their obstacle cell (a
  /// taut path bends nowhere else), and only those within the ellipse of the upper bound.
  double shortest(const Point2D& a, const Point2D& b,
                  double upper_bound = std::numeric_limits<double>::infinity()) const
  {
    if (blocked(static_cast<int>(std::floor(a.x)), static_cast<int>(std::floor(a.y))) ||
        blocked(static_cast<int>(std::floor(b.x)), static_cast<int>(std::floor(b.y))))
      return std::numeric_limits<double>::infinity();
    if (lineOfSight(a, b))
      return gap(a, b);
    const int n = static_cast<int>(corners_.size());
    const int start = n;
    std::vector<double> cost(n + 1, std::numeric_limits<double>::infinity());
    std::vector<char> closed(n + 1, 0);
    double best = upper_bound * (1.0 + 1e-9) + 1e-9;
    double found = std::numeric_limits<double>::infinity();
    using Entry = std::pair<double, int>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
    const auto point = [&](int id) { return id == start ? a : corners_[id].p; };
    cost[start] = 0.0;
    open.push({gap(a, b), start});
    while (!open.empty())
    {
      const auto [f, u] = open.top();
      open.pop();
      if (f >= best)
        break;
      if (closed[u])
        continue;
      closed[u] = 1;
      const Point2D pu = point(u);
      const double gu = cost[u];
      // A taut path leaves a corner along a line that does not cut its blocked cell either.
      const auto leavesTaut = [&](const Point2D& q) {
        return u == start || (q.x - pu.x) * corners_[u].qx * (q.y - pu.y) * corners_[u].qy <= 0.0;
      };
      if (gu + gap(pu, b) < best && leavesTaut(b) && lineOfSight(pu, b))
      {
        best = gu + gap(pu, b);
        found = best;
      }
      // Corners within the ellipse |pu v| + |v b| < best - gu, bucket by bucket.
      const double reach = best - gu;
      const double cx = 0.5 * (pu.x + b.x), cy = 0.5 * (pu.y + b.y);
      const double half = std::min(0.5 * reach, static_cast<double>(width_ + height_));
      const int c0 = std::max(0, static_cast<int>((cx - half) / kBucket));
      const int c1 = std::min(buckets_per_row_ - 1, static_cast<int>((cx + half) / kBucket));
      const int r0 = std::max(0, static_cast<int>((cy - half) / kBucket));
      const int r1 = std::min(static_cast<int>(buckets_.size()) / buckets_per_row_ - 1,
                              static_cast<int>((cy + half) / kBucket));
      for (int br = r0; br <= r1; ++br)
        for (int bc = c0; bc <= c1; ++bc)
        {
          // The bucket's nearest points to pu and b bound the detour through it from below.
          const auto boxDistance = [&](const Point2D& p)
          {
            const double ex = std::max({bc * kBucket - p.x, 0.0, p.x - (bc + 1) * kBucket});
            const double ey = std::max({br * kBucket - p.y, 0.0, p.y - (br + 1) * kBucket});
            return std::sqrt(ex * ex + ey * ey);
          };
          if (boxDistance(pu) + boxDistance(b) >= reach)
            continue;
          for (int v : buckets_[br * buckets_per_row_ + bc])
          {
            if (closed[v])
              continue;
            const Corner& corner = corners_[v];
            const double ex = corner.p.x - pu.x, ey = corner.p.y - pu.y;
            // Entered along a line into the blocked quadrant's side: no taut path bends here.
            if (ex * corner.qx * ey * corner.qy > 0.0)
              continue;
            const double g = gu + std::sqrt(ex * ex + ey * ey);
            const double h = gap(corner.p, b);
            if (g >= cost[v] || g + h >= best || !leavesTaut(corner.p))
              continue;
            if (!lineOfSight(pu, corner.p))
              continue;
            cost[v] = g;
            open.push({g + h, v});
          }
        }
    }
    return found;
  }

private:
  struct Corner
  {
    Point2D p;
    int qx, qy;  ///< The blocked cell lies in direction (qx, qy) from p
  };

  static constexpr int kBucket = 16;       ///< Side of the corner buckets [cells]
  static constexpr double kSameT = 1e-12;  ///< Crossings closer than this are one corner

  static double gap(const Point2D& a, const Point2D& b)
  {
    return std::sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y));
  }

  int bucketOf(int i, int j) const { return (j / kBucket) * buckets_per_row_ + i / kBucket; }

  /// A segment on the grid line `line` (y = line, or x = line when vertical) from u0 to u1: a
  /// limit of free paths when it can stay on free sides, switching sides where both are free.
  bool alongGridLine(double u0, double u1, int line, bool vertical) const
  {
    if (u0 > u1)
      std::swap(u0, u1);
    const auto free = [&](int along, int across)
    { return vertical ? !blocked(across, along) : !blocked(along, across); };
    bool low = true, high = true;  // reachable sides: below / above the line (left / right)
    double u = u0;
    for (;;)
    {
      const double next = std::min(u1, std::floor(u) + 1.0);
      const int cell = static_cast<int>(std::floor(0.5 * (u + next)));
      const bool low_free = free(cell, line - 1), high_free = free(cell, line);
      low = low && low_free;
      high = high && high_free;
      if (!low && !high)
        return false;
      if (low_free && high_free)
        low = high = true;
      if (next >= u1)
        return true;
      u = next;
    }
  }

  int width_, height_;
  std::vector<char> blocked_;
  std::vector<Corner> corners_;
  int buckets_per_row_ = 1;
  std::vector<std::vector<int>> buckets_;
};

}  // namespace diff_drive_nav
