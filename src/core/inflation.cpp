#include "diff_drive_nav/core/inflation.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "diff_drive_nav/core/robot_params.h"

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
void distanceTransform1d(const std::vector<double>& f, std::vector<double>& d)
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
      start = ((f[q] + q * static_cast<double>(q)) - (f[p] + p * static_cast<double>(p))) /
              (2.0 * (q - p));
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
    const double offset = q - apex[k];
    d[q] = offset * offset + f[apex[k]];
  }
}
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
  if (occupied_threshold < 1 || occupied_threshold > 100)
    throw std::invalid_argument("occupied_threshold = " + std::to_string(occupied_threshold) +
                                ": must be in [1, 100]");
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

}  // namespace diff_drive_nav
