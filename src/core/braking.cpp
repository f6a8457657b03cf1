#include "diff_drive_nav/core/braking.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "diff_drive_nav/core/corner_check.h"
#include "diff_drive_nav/core/cubic_spline.h"
#include "diff_drive_nav/core/validation.h"

namespace diff_drive_nav
{
namespace
{
/// Travel between two samples of a check, in cells: half a cell cannot jump over one.
constexpr double kSampleSpacingInCells = 0.5;
/// A rest shorter than this [s] is no braking: the reference is at its end already.
constexpr double kMinBrakingTime = 1e-3;
/// Bisection steps of shortcutFromRest along an edge: 2^-12 of it, under a millimetre on a 4 m
/// edge.
constexpr int kShortcutBisections = 12;
}  // namespace

SplineTrajectory brakeAlong(const SplineTrajectory& trajectory, double clock, double rate,
                            double deceleration, double sample_period)
{
  if (trajectory.empty())
    throw std::invalid_argument("brakeAlong: the trajectory is empty");
  requireInRange("clock", clock, 0.0, trajectory.duration());
  requireInRange("rate", rate, 0.0, 1.0, Bound::kOpen);
  requirePositive("deceleration", deceleration);
  requirePositive("sample_period", sample_period);
  const TrajectoryPoint start = trajectory.evaluate(clock);
  const double left = trajectory.duration() - clock;
  const double speed = rate * start.linear_speed;  // v0
  if (speed < kRestSpeed || left < kMinBrakingTime)
    return {};
  const double stop_time = speed / deceleration;  // T
  // Braked, the path parameter advances rate T / 2; a trajectory that ends sooner brakes by
  // itself (at the rate the clock runs).
  const bool own_rest = left <= 0.5 * rate * stop_time;
  const double duration = own_rest ? left / rate : stop_time;
  const auto intervals =
      static_cast<std::size_t>(std::max(2.0, std::ceil(duration / sample_period)));
  std::vector<double> times;
  std::vector<double> xs;
  std::vector<double> ys;
  for (std::size_t k = 0; k <= intervals; ++k)
  {
    const double t = duration * static_cast<double>(k) / static_cast<double>(intervals);
    const double s = rate * (own_rest ? t : t - t * t / (2.0 * stop_time));
    const Eigen::Vector2d p =
        trajectory.evaluate(std::min(trajectory.duration(), clock + s)).position;
    times.push_back(t);
    xs.push_back(p.x());
    ys.push_back(p.y());
  }
  PiecewiseCubic x = fitClampedCubicSpline(times, xs, rate * start.velocity.x(), 0.0);
  PiecewiseCubic y = fitClampedCubicSpline(times, ys, rate * start.velocity.y(), 0.0);
  const SplineTrajectory braked(x, y, 0.0);
  return SplineTrajectory(std::move(x), std::move(y), braked.evaluate(duration).heading);
}

std::optional<Eigen::Vector2d> firstBlockedPoint(const SplineTrajectory& trajectory,
                                                 const OccupancyGrid& grid, double max_linear_speed,
                                                 double clearance)
{
  requirePositive("max_linear_speed", max_linear_speed);
  if (trajectory.empty())
    return std::nullopt;
  const double step = kSampleSpacingInCells * grid.resolution() / max_linear_speed;
  const auto samples = static_cast<std::size_t>(std::ceil(trajectory.duration() / step));
  for (std::size_t k = 0; k <= samples; ++k)
  {
    const double t = std::min(trajectory.duration(), step * static_cast<double>(k));
    const Eigen::Vector2d point = trajectory.evaluate(t).position;
    if (!isClear(grid, point, clearance))
      return point;
  }
  return std::nullopt;
}

bool isSegmentClear(const OccupancyGrid& grid, const Eigen::Vector2d& from,
                    const Eigen::Vector2d& to, double clearance)
{
  const double length = (to - from).norm();
  const auto samples =
      static_cast<std::size_t>(std::ceil(length / (kSampleSpacingInCells * grid.resolution())));
  for (std::size_t k = 0; k <= samples; ++k)
  {
    const double f = samples == 0 ? 0.0 : static_cast<double>(k) / static_cast<double>(samples);
    if (!isClear(grid, from + f * (to - from), clearance))
      return false;
  }
  return true;
}

std::vector<Eigen::Vector2d> shortcutFromRest(const OccupancyGrid& grid,
                                              const Eigen::Vector2d& rest,
                                              const std::vector<Eigen::Vector2d>& plan,
                                              double clearance)
{
  if (plan.size() < 2)
    throw std::invalid_argument("shortcutFromRest: the plan needs at least 2 points, it has " +
                                std::to_string(plan.size()));
  // The farthest vertex in sight (not the first one out of sight: a later one may be seen past
  // an obstacle the path went round).
  std::size_t seen = 0;
  for (std::size_t i = plan.size() - 1; i >= 1 && seen == 0; --i)
    if (isSegmentClear(grid, rest, plan[i], clearance))
      seen = i;
  std::vector<Eigen::Vector2d> waypoints = {rest};
  if (seen + 1 < plan.size())
  {
    // Along the edge after it, the farthest point found clear by bisection.
    const Eigen::Vector2d from = plan[seen], edge = plan[seen + 1] - plan[seen];
    double clear = 0.0, blocked = 1.0;
    for (int step = 0; step < kShortcutBisections; ++step)
    {
      const double middle = 0.5 * (clear + blocked);
      (isSegmentClear(grid, rest, from + middle * edge, clearance) ? clear : blocked) = middle;
    }
    waypoints.push_back(from + clear * edge);
  }
  else
    waypoints.push_back(plan[seen]);
  for (std::size_t i = seen + 1; i < plan.size(); ++i)
    waypoints.push_back(plan[i]);
  return waypoints;
}

}  // namespace diff_drive_nav
