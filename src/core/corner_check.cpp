#include "diff_drive_nav/core/corner_check.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "diff_drive_nav/core/footprint.h"
#include "diff_drive_nav/core/robot_params.h"
#include "diff_drive_nav/core/validation.h"

namespace diff_drive_nav
{
namespace
{
/// Travel between two samples of the check, in cells: half a cell cannot jump over one.
constexpr double kSampleSpacingInCells = 0.5;

Eigen::Vector2d closestPointOnEdge(const Eigen::Vector2d& point, const Eigen::Vector2d& from,
                                   const Eigen::Vector2d& to)
{
  const Eigen::Vector2d edge = to - from;
  const double along = std::clamp((point - from).dot(edge) / edge.squaredNorm(), 0.0, 1.0);
  return from + along * edge;
}

/// Inserts the middle of each offending edge long enough to split; returns how many.
std::size_t splitOffendingEdges(const std::vector<Deviation>& deviations, double min_split_length,
                                std::vector<Eigen::Vector2d>& waypoints)
{
  std::vector<std::size_t> segments;
  for (const Deviation& deviation : deviations)
    if ((waypoints[deviation.segment + 1] - waypoints[deviation.segment]).norm() >=
        min_split_length)
      segments.push_back(deviation.segment);
  // From the back, so the indices of the edges still to split stay valid.
  std::sort(segments.rbegin(), segments.rend());
  segments.erase(std::unique(segments.begin(), segments.end()), segments.end());
  for (std::size_t segment : segments)
  {
    const Eigen::Vector2d middle = 0.5 * (waypoints[segment] + waypoints[segment + 1]);
    waypoints.insert(waypoints.begin() + static_cast<std::ptrdiff_t>(segment) + 1, middle);
  }
  return segments.size();
}
}  // namespace

void CornerCheckParams::validate() const
{
  requireAtLeast("max_corner_rounds", max_corner_rounds, 1);
  requirePositive("min_split_length", min_split_length);
  requireNonNegative("corner_clearance", clearance);
}

bool isFree(const OccupancyGrid& grid, const Eigen::Vector2d& point)
{
  CellIndex cell;
  if (!grid.worldToCell(point.x(), point.y(), cell))
    return false;
  const std::int8_t value = grid.at(cell);
  return value >= kFreeCell && value <= kMaxFreeCellValue;
}

double obstacleDistance(const OccupancyGrid& grid, const Eigen::Vector2d& point, double reach)
{
  double gx = 0.0, gy = 0.0;
  grid.worldToGrid(point.x(), point.y(), gx, gy);
  if (!std::isfinite(gx) || !std::isfinite(gy))
    return 0.0;
  const double r = reach / grid.resolution();
  // [cells^2]: the nearest obstacle cell's square in the window (none: infinite, so that the
  // result is reach itself, not reach through a rounded square root).
  double nearest_squared = std::numeric_limits<double>::infinity();
  visitObstacleCellsNear(grid, gx, gy, r, kOccupiedCell,
                         [&](double distance_squared)
                         {
                           nearest_squared = std::min(nearest_squared, distance_squared);
                           return false;
                         });
  // The outside of the grid is a wall (as in the planner's ClearanceField).
  const double border = std::max(0.0, std::min({gx, gy, grid.width() - gx, grid.height() - gy}));
  const double best = std::min(border, std::sqrt(nearest_squared));
  return std::min(best * grid.resolution(), reach);  // reach exactly when nothing is nearer
}

bool isClear(const OccupancyGrid& grid, const Eigen::Vector2d& point, double clearance)
{
  return isFree(grid, point) &&
         (clearance <= 0.0 || obstacleDistance(grid, point, clearance) >= clearance);
}

std::vector<Deviation> findDeviations(const SplineTrajectory& trajectory,
                                      const std::vector<Eigen::Vector2d>& waypoints,
                                      const OccupancyGrid& grid, double max_linear_speed,
                                      double clearance)
{
  requirePositive("max_linear_speed", max_linear_speed);
  if (waypoints.size() != trajectory.segmentCount() + 1)
    throw std::invalid_argument("corner check: " + std::to_string(waypoints.size()) +
                                " waypoints for " + std::to_string(trajectory.segmentCount()) +
                                " segments");
  const double step = kSampleSpacingInCells * grid.resolution() / max_linear_speed;
  std::vector<Deviation> deviations;
  for (std::size_t i = 0; i < trajectory.segmentCount(); ++i)
  {
    const double duration = trajectory.knotTimes()[i + 1] - trajectory.knotTimes()[i];
    const CubicSegment& x = trajectory.x().segments()[i];
    const CubicSegment& y = trajectory.y().segments()[i];
    const auto samples = static_cast<std::size_t>(std::ceil(duration / step));
    for (std::size_t k = 0; k <= samples; ++k)
    {
      const double s = std::min(duration, step * static_cast<double>(k));
      const Eigen::Vector2d point(x.value(s), y.value(s));
      if (!isClear(grid, point, clearance) &&
          isClear(grid, closestPointOnEdge(point, waypoints[i], waypoints[i + 1]), clearance))
      {
        deviations.push_back({i, point});
        break;
      }
    }
  }
  return deviations;
}

CollisionFreeFit fitCollisionFreeTrajectory(const std::vector<Eigen::Vector2d>& waypoints,
                                            double final_heading, const TrajectoryLimits& limits,
                                            const OccupancyGrid& grid,
                                            const CornerCheckParams& params,
                                            const Eigen::Vector2d& start_velocity)
{
  params.validate();
  CollisionFreeFit fit;
  fit.waypoints = waypoints;
  fit.trajectory = fitTimedTrajectory(fit.waypoints, final_heading, limits, start_velocity);
  fit.remaining = findDeviations(fit.trajectory, fit.waypoints, grid, limits.max_linear_speed,
                                 params.clearance);
  while (!fit.remaining.empty() && fit.rounds < params.max_corner_rounds)
  {
    const std::size_t inserted =
        splitOffendingEdges(fit.remaining, params.min_split_length, fit.waypoints);
    if (inserted == 0)
      break;
    fit.inserted_waypoints += inserted;
    ++fit.rounds;
    fit.trajectory = fitTimedTrajectory(fit.waypoints, final_heading, limits, start_velocity);
    fit.remaining = findDeviations(fit.trajectory, fit.waypoints, grid, limits.max_linear_speed,
                                   params.clearance);
  }
  return fit;
}

}  // namespace diff_drive_nav
