#include "diff_drive_nav/core/inflation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "diff_drive_nav/core/robot_params.h"
#include "diff_drive_nav/core/validation.h"

namespace diff_drive_nav
{
namespace
{
constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// A cell exactly robot_radius away counts as inside; this absorbs the rounding of
/// (radius / resolution)^2 (0.2 / 0.05 is not exactly 4 in floating point) [cells^2].
constexpr double kRadiusRoundingTolerance = 1e-9;

/// 1D squared distance transform of a sampled function f (lower envelope of the parabolas
/// (q - p)^2 + f(p) over the finite samples p). Entries of f may be +infinity (no seed).
void distanceTransform1d(const std::vector<double>& f, std::vector<double>& d, double shift = 0.0)
{
  const int n = static_cast<int>(f.size());
  std::vector<int> apex;       // positions of the parabolas of the envelope
  std::vector<double> bounds;  // bounds[k]: where parabola k starts to be the lowest
  apex.reserve(n);
  bounds.reserve(n + 1);
  for (int q = 0; q < n; ++q)
  {
    if (f[q] == kInfinity)
      continue;
    double start = -kInfinity;
    while (!apex.empty())
    {
      const int p = apex.back();
      const double vq = q + shift, vp = p + shift;
      start = ((f[q] + vq * vq) - (f[p] + vp * vp)) / (2.0 * (q - p));
      if (start > bounds.back())
        break;
      apex.pop_back();
      bounds.pop_back();
      start = -kInfinity;
    }
    apex.push_back(q);
    bounds.push_back(start);
  }
  d.assign(n, kInfinity);
  if (apex.empty())
    return;
  std::size_t k = 0;
  for (int q = 0; q < n; ++q)
  {
    while (k + 1 < apex.size() && bounds[k + 1] < q)
      ++k;
    const double offset = q - (apex[k] + shift);
    d[q] = offset * offset + f[apex[k]];
  }
}

/// 1D squared distance from each sample's centre to the nearest unit interval (square side)
/// of the samples p, plus f(p): min over p of max(|q - p| - 1/2, 0)^2 + f(p). For p < q the term
/// is the parabola with apex p + 1/2, for p > q the one with apex p - 1/2, for p = q f(q); each
/// envelope over-estimates the others' terms, so the minimum of the three is exact.
void squareDistanceTransform1d(const std::vector<double>& f, std::vector<double>& d,
                               std::vector<double>& scratch)
{
  distanceTransform1d(f, d, 0.5);
  distanceTransform1d(f, scratch, -0.5);
  for (std::size_t q = 0; q < f.size(); ++q)
    d[q] = std::min({d[q], scratch[q], f[q]});
}

/// Squared distance from a point to the unit square [col, col + 1] x [row, row + 1].
double squaredDistanceToCell(double x, double y, int col, int row)
{
  const double dx = std::max({col - x, 0.0, x - (col + 1)});
  const double dy = std::max({row - y, 0.0, y - (row + 1)});
  return dx * dx + dy * dy;
}

/// Squared distance from a point to the segment a-b.
double squaredDistanceToSegment(double px, double py, double ax, double ay, double bx, double by)
{
  const double ux = bx - ax, uy = by - ay;
  const double length2 = ux * ux + uy * uy;
  double t = length2 > 0.0 ? ((px - ax) * ux + (py - ay) * uy) / length2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  const double dx = ax + t * ux - px, dy = ay + t * uy - py;
  return dx * dx + dy * dy;
}

/// True when the segment a-b meets the unit square of the cell (Liang-Barsky clipping).
bool segmentMeetsCell(double ax, double ay, double bx, double by, int col, int row)
{
  double t0 = 0.0, t1 = 1.0;
  const double d[2] = {bx - ax, by - ay};
  const double lo[2] = {col - ax, row - ay};
  const double hi[2] = {col + 1 - ax, row + 1 - ay};
  for (int k = 0; k < 2; ++k)
  {
    if (d[k] == 0.0)
    {
      if (lo[k] > 0.0 || hi[k] < 0.0)
        return false;
      continue;
    }
    double ta = lo[k] / d[k], tb = hi[k] / d[k];
    if (ta > tb)
      std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1)
      return false;
  }
  return true;
}

/// Squared distance between the segment a-b and the unit square of the cell.
double squaredSegmentCellDistance(double ax, double ay, double bx, double by, int col, int row)
{
  if (segmentMeetsCell(ax, ay, bx, by, col, row))
    return 0.0;
  // Disjoint convex sets: the nearest pair has an endpoint of the segment or a corner of the
  // square.
  double best =
      std::min(squaredDistanceToCell(ax, ay, col, row), squaredDistanceToCell(bx, by, col, row));
  for (int corner = 0; corner < 4; ++corner)
    best = std::min(
        best, squaredDistanceToSegment(col + (corner & 1), row + (corner >> 1), ax, ay, bx, by));
  return best;
}

/// Half the diagonal of a cell: how far a point of a cell is from its centre at most [cells].
constexpr double kHalfCellDiagonal = 0.70710678118654757;

/// Sphere tracing switches to the exact check of a piece of the segment where the free step
/// gets shorter than this [cells], and checks pieces this long [cells].
constexpr double kExactStepBelow = 0.5;
constexpr double kExactPieceLength = 2.0;
/// How far beyond the required clearance a cheap lower bound must put an obstacle square to
/// skip its exact distance [cells] (far above the rounding of either).
constexpr double kBoundMargin = 1e-9;
}  // namespace

std::vector<double> squaredDistanceTransform(const std::vector<bool>& is_seed, int width,
                                             int height)
{
  if (width < 0 || height < 0 || is_seed.size() != static_cast<std::size_t>(width) * height)
    throw std::invalid_argument("squaredDistanceTransform: " + std::to_string(is_seed.size()) +
                                " flags for a " + std::to_string(width) + " x " +
                                std::to_string(height) + " grid");
  std::vector<double> distance(is_seed.size());
  for (std::size_t i = 0; i < is_seed.size(); ++i)
    distance[i] = is_seed[i] ? 0.0 : kInfinity;

  // Separable: exact 1D transforms along the columns, then along the rows of that result.
  std::vector<double> line, transformed;
  for (int col = 0; col < width; ++col)
  {
    line.resize(height);
    for (int row = 0; row < height; ++row)
      line[row] = distance[row * width + col];
    distanceTransform1d(line, transformed);
    for (int row = 0; row < height; ++row)
      distance[row * width + col] = transformed[row];
  }
  for (int row = 0; row < height; ++row)
  {
    line.assign(distance.begin() + row * width, distance.begin() + (row + 1) * width);
    distanceTransform1d(line, transformed);
    std::copy(transformed.begin(), transformed.end(), distance.begin() + row * width);
  }
  return distance;
}

double InflationParams::inflationRadius(double resolution) const
{
  return robot_radius + safety_margin + (cover_cells ? std::sqrt(2.0) * resolution : 0.0);
}

void InflationParams::validate() const
{
  requireNonNegative("robot_radius", robot_radius);
  requireNonNegative("safety_margin", safety_margin);
  requireInRange("occupied_threshold", occupied_threshold, 1, 100);
}

bool isObstacleCell(std::int8_t value, const InflationParams& params)
{
  if (value < 0)
    return !params.allow_unknown;
  return value >= params.occupied_threshold;
}

OccupancyGrid inflate(const OccupancyGrid& map, const InflationParams& params)
{
  params.validate();
  // A ring of virtual obstacle cells around the map grows the border like any wall.
  const int padded_width = map.width() + 2;
  const int padded_height = map.height() + 2;
  std::vector<bool> is_obstacle(static_cast<std::size_t>(padded_width) * padded_height, true);
  for (int row = 0; row < map.height(); ++row)
    for (int col = 0; col < map.width(); ++col)
      is_obstacle[(row + 1) * padded_width + col + 1] = isObstacleCell(map.at({col, row}), params);
  const std::vector<double> squared_distance =
      squaredDistanceTransform(is_obstacle, padded_width, padded_height);

  const double radius_cells = params.inflationRadius(map.resolution()) / map.resolution();
  const double squared_radius = radius_cells * radius_cells + kRadiusRoundingTolerance;
  OccupancyGrid inflated(map.width(), map.height(), map.resolution(), map.origin(), kFreeCell);
  for (int row = 0; row < map.height(); ++row)
  {
    for (int col = 0; col < map.width(); ++col)
    {
      const double d2 = squared_distance[(row + 1) * padded_width + col + 1];
      if (d2 == 0.0)
        inflated.set({col, row}, kOccupiedCell);
      else if (d2 <= squared_radius)
        inflated.set({col, row}, kInflatedCell);
    }
  }
  return inflated;
}

ClearanceField::ClearanceField(const OccupancyGrid& map, const InflationParams& params)
    : width_(map.width()),
      height_(map.height()),
      required_(params.inflationRadius(map.resolution()) / map.resolution())
{
  params.validate();
  const std::size_t cells = static_cast<std::size_t>(width_) * height_;
  obstacle_.assign(cells, 0);
  for (int row = 0; row < height_; ++row)
    for (int col = 0; col < width_; ++col)
      obstacle_[static_cast<std::size_t>(row) * width_ + col] =
          isObstacleCell(map.at({col, row}), params) ? 1 : 0;
  next_obstacle_.resize(static_cast<std::size_t>(width_ + 1) * height_);
  for (int row = 0; row < height_; ++row)
  {
    int* next = &next_obstacle_[static_cast<std::size_t>(row) * (width_ + 1)];
    next[width_] = width_;
    for (int col = width_ - 1; col >= 0; --col)
      next[col] = obstacle_[static_cast<std::size_t>(row) * width_ + col] ? col : next[col + 1];
  }

  // Padded by a ring of obstacle cells (the outside of the map), columns then rows.
  const int pw = width_ + 2, ph = height_ + 2;
  std::vector<double> squared(static_cast<std::size_t>(pw) * ph, 0.0);
  for (int row = 0; row < height_; ++row)
    for (int col = 0; col < width_; ++col)
      squared[static_cast<std::size_t>(row + 1) * pw + col + 1] =
          obstacle_[static_cast<std::size_t>(row) * width_ + col] ? 0.0 : kInfinity;
  std::vector<double> line, transformed, scratch;
  for (int col = 0; col < pw; ++col)
  {
    line.resize(ph);
    for (int row = 0; row < ph; ++row)
      line[row] = squared[static_cast<std::size_t>(row) * pw + col];
    squareDistanceTransform1d(line, transformed, scratch);
    for (int row = 0; row < ph; ++row)
      squared[static_cast<std::size_t>(row) * pw + col] = transformed[row];
  }
  centre_clearance_.assign(cells, 0.0);
  for (int row = 0; row < ph; ++row)
  {
    line.assign(squared.begin() + static_cast<std::ptrdiff_t>(row) * pw,
                squared.begin() + static_cast<std::ptrdiff_t>(row + 1) * pw);
    squareDistanceTransform1d(line, transformed, scratch);
    if (row == 0 || row == ph - 1)
      continue;
    for (int col = 1; col + 1 < pw; ++col)
      centre_clearance_[static_cast<std::size_t>(row - 1) * width_ + col - 1] =
          std::sqrt(transformed[col]);
  }

  cell_map_ = OccupancyGrid(width_, height_, map.resolution(), map.origin(), kFreeCell);
  for (int row = 0; row < height_; ++row)
  {
    for (int col = 0; col < width_; ++col)
    {
      if (isObstacle(col, row))
        cell_map_.set({col, row}, kOccupiedCell);
      else if (!isAdmissible(col + 0.5, row + 0.5))
        cell_map_.set({col, row}, centreClearance(col, row) + kHalfCellDiagonal > required_ + kSlack
                                      ? kPartlyFreeCell
                                      : kInflatedCell);
    }
  }
}

bool ClearanceField::isObstacle(int col, int row) const
{
  return col < 0 || row < 0 || col >= width_ || row >= height_ ||
         obstacle_[static_cast<std::size_t>(row) * width_ + col] != 0;
}

double ClearanceField::clearance(double x, double y) const
{
  if (!(x >= 0.0 && y >= 0.0 && x < width_ && y < height_))  // also NaN
    return 0.0;
  const int col = static_cast<int>(x), row = static_cast<int>(y);
  if (isObstacle(col, row))
    return 0.0;
  const double centre = centreClearance(col, row);
  const double offset = std::hypot(x - (col + 0.5), y - (row + 0.5));
  const double limit = required_ + kExactBand;
  if (centre - offset >= limit)
    return centre - offset;
  // Exact: every obstacle square within reach of the point (the nearest is within
  // centre + offset), and the outside of the map.
  const double reach = std::min(centre + offset, limit);
  const double border = std::min({x, y, width_ - x, height_ - y});
  double best = border * border;
  const int col_begin = std::max(0, static_cast<int>(std::floor(x - reach)));
  const int col_end = std::min(width_ - 1, static_cast<int>(std::floor(x + reach)));
  const int row_begin = std::max(0, static_cast<int>(std::floor(y - reach)));
  const int row_end = std::min(height_ - 1, static_cast<int>(std::floor(y + reach)));
  for (int r = row_begin; r <= row_end; ++r)
  {
    const int* next = nextObstacleRow(r);
    for (int c = next[col_begin]; c <= col_end; c = next[c + 1])
      best = std::min(best, squaredDistanceToCell(x, y, c, r));
  }
  return std::min(std::sqrt(best), std::max(reach, centre - offset));
}

bool ClearanceField::isSegmentAdmissible(double x0, double y0, double x1, double y1) const
{
  const double length = std::hypot(x1 - x0, y1 - y0);
  if (!std::isfinite(length))
    return false;
  const double ux = length > 0.0 ? (x1 - x0) / length : 0.0;
  const double uy = length > 0.0 ? (y1 - y0) / length : 0.0;
  const double needed = required_ + kSlack;
  double t = 0.0;
  for (;;)
  {
    const double px = x0 + t * ux, py = y0 + t * uy;
    if (!(px >= 0.0 && py >= 0.0 && px < width_ && py < height_))
      return false;
    const int col = static_cast<int>(px), row = static_cast<int>(py);
    if (obstacle_[static_cast<std::size_t>(row) * width_ + col])  // on the map: checked above
      return false;
    // The cheap lower bound of the clearance (centre's exact value less the offset from it).
    const double dx = px - (col + 0.5), dy = py - (row + 0.5);
    const double step = centreClearance(col, row) - std::sqrt(dx * dx + dy * dy) - required_;
    if (step >= kExactStepBelow)
    {
      // The open disc of radius step around p is admissible.
      if (length - t < step)
        return true;
      t += step;
      continue;
    }
    // Close to an obstacle: the next piece exactly against the obstacle squares near it.
    const double end = std::min(length, t + kExactPieceLength);
    const double qx = x0 + end * ux, qy = y0 + end * uy;
    // The outside of the map: the distance to it is concave along the segment, least at an end.
    if (std::min({px, py, width_ - px, height_ - py, qx, qy, width_ - qx, height_ - qy}) <= needed)
      return false;
    const double needed2 = needed * needed;
    // Truncation, not std::floor (a libm call per bound in the hottest loop of a roadmap
    // build): the same after the clamps, as the lower bounds are clamped at 0 and the upper
    // ones are not negative (p and q lie on the map).
    const int col_begin = std::max(0, static_cast<int>(std::min(px, qx) - needed));
    const int col_end = std::min(width_ - 1, static_cast<int>(std::max(px, qx) + needed));
    const int row_begin = std::max(0, static_cast<int>(std::min(py, qy) - needed));
    const int row_end = std::min(height_ - 1, static_cast<int>(std::max(py, qy) + needed));
    // Two cheap lower bounds of a square's distance from the piece let most squares of the
    // window go without the exact distance: the distance between the square and the piece's
    // bounding box, and the square's distance from the piece's line (its centre's offset less
    // the square's half extent across the line). A square passes on them only when one is
    // clearly beyond `needed` (kBoundMargin against rounding), so the result is the exact one.
    const double box_x0 = std::min(px, qx), box_x1 = std::max(px, qx);
    const double box_y0 = std::min(py, qy), box_y1 = std::max(py, qy);
    const double far = needed + kBoundMargin, far2 = far * far;
    const double half_extent = 0.5 * (std::abs(uy) + std::abs(ux));  // across the unit normal
    for (int r = row_begin; r <= row_end; ++r)
    {
      const int* next = nextObstacleRow(r);
      if (next[col_begin] > col_end)
        continue;  // no obstacle in the window's row
      const double gap_y = std::max({box_y0 - (r + 1), 0.0, r - box_y1});
      const double line_offset_y = ux * (r + 0.5 - py);
      for (int c = next[col_begin]; c <= col_end; c = next[c + 1])
      {
        const double gap_x = std::max({box_x0 - (c + 1), 0.0, c - box_x1});
        if (gap_x * gap_x + gap_y * gap_y > far2 ||
            std::abs(line_offset_y - uy * (c + 0.5 - px)) - half_extent > far)
          continue;
        if (squaredSegmentCellDistance(px, py, qx, qy, c, r) <= needed2)
          return false;
      }
    }
    if (end >= length)
      return true;
    t = end;
  }
}

}  // namespace diff_drive_nav
