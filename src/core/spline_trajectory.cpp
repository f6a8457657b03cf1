#include "diff_drive_nav/core/spline_trajectory.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "diff_drive_nav/core/angles.h"

namespace diff_drive_nav
{
namespace
{
double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b)
{
  return a.x() * b.y() - a.y() * b.x();
}

void requireFiniteCoefficients(const PiecewiseCubic& axis, const char* name)
{
  for (const CubicSegment& segment : axis.segments())
    if (!std::isfinite(segment.a) || !std::isfinite(segment.b) || !std::isfinite(segment.c) ||
        !std::isfinite(segment.d))
      throw std::invalid_argument(std::string("trajectory: a coefficient of ") + name +
                                  " is not finite");
}

/// Heading where the speed vanishes. Leaving a rest point, v(s) ~ a s + j s^2 / 2 points along
/// the acceleration a (or the jerk j when a = 0); arriving (s < 0) it points along -a (or +j).
double restHeading(const Eigen::Vector2d& acceleration, const Eigen::Vector2d& jerk, bool arriving,
                   double fallback)
{
  if (acceleration.norm() >= kRestSpeed)
  {
    const Eigen::Vector2d direction = arriving ? Eigen::Vector2d(-acceleration) : acceleration;
    return wrapAngle(std::atan2(direction.y(), direction.x()));
  }
  if (jerk.norm() >= kRestSpeed)
    return wrapAngle(std::atan2(jerk.y(), jerk.x()));
  return fallback;
}

/// Limit of cross(v, a) / |v|^2 where v = 0: with v ~ a s + j s^2 / 2 it is
/// cross(a, j) / (2 |a|^2), on either side of the rest point.
double restYawRate(const Eigen::Vector2d& acceleration, const Eigen::Vector2d& jerk)
{
  const double squared = acceleration.squaredNorm();
  return squared >= kRestSpeed * kRestSpeed ? cross(acceleration, jerk) / (2.0 * squared) : 0.0;
}
}  // namespace

SplineTrajectory::SplineTrajectory(PiecewiseCubic x, PiecewiseCubic y, double final_heading)
    : x_(std::move(x)), y_(std::move(y)), final_heading_(final_heading)
{
  if (x_.knotTimes() != y_.knotTimes())
    throw std::invalid_argument("trajectory: the x and y splines have different knot times");
  if (!x_.empty() && x_.startTime() != 0.0)
    throw std::invalid_argument("trajectory: the first knot time must be 0, got " +
                                std::to_string(x_.startTime()));
  if (!std::isfinite(final_heading_))
    throw std::invalid_argument("trajectory: final_heading is not finite");
  requireFiniteCoefficients(x_, "x");
  requireFiniteCoefficients(y_, "y");
}

Eigen::Vector2d SplineTrajectory::waypoint(std::size_t i) const
{
  const double t = knotTimes().at(i);
  return {x_.evaluate(t).value, y_.evaluate(t).value};
}

TrajectoryPoint SplineTrajectory::evaluate(double t) const
{
  const double clamped = std::clamp(t, 0.0, duration());
  const std::size_t index = x_.segmentIndex(clamped);
  TrajectoryPoint point = evaluateInSegment(index, clamped - knotTimes()[index]);
  if (t != clamped)  // outside [0, duration] the reference stands still
  {
    point.velocity.setZero();
    point.acceleration.setZero();
    point.linear_speed = 0.0;
    point.angular_speed = 0.0;
  }
  return point;
}

TrajectoryPoint SplineTrajectory::evaluateInSegment(std::size_t i, double s) const
{
  const CubicSegment& x = x_.segments()[i];
  const CubicSegment& y = y_.segments()[i];
  const Eigen::Vector2d velocity(x.firstDerivative(s), y.firstDerivative(s));
  const Eigen::Vector2d acceleration(x.secondDerivative(s), y.secondDerivative(s));
  const Eigen::Vector2d jerk(x.thirdDerivative(), y.thirdDerivative());

  TrajectoryPoint point;
  point.position = {x.value(s), y.value(s)};
  point.velocity = velocity;
  point.acceleration = acceleration;
  point.linear_speed = velocity.norm();
  if (point.linear_speed >= kRestSpeed)
  {
    point.heading = wrapAngle(std::atan2(velocity.y(), velocity.x()));
    point.angular_speed = cross(velocity, acceleration) / velocity.squaredNorm();
  }
  else
  {
    const bool arriving = i + 1 == segmentCount() && s >= knotTimes()[i + 1] - knotTimes()[i];
    point.heading = restHeading(acceleration, jerk, arriving, final_heading_);
    point.angular_speed = restYawRate(acceleration, jerk);
  }
  return point;
}

SplineTrajectory fitRestToRestTrajectory(const std::vector<double>& knot_times,
                                         const std::vector<Eigen::Vector2d>& waypoints,
                                         double final_heading)
{
  if (waypoints.size() != knot_times.size())
    throw std::invalid_argument("trajectory: " + std::to_string(waypoints.size()) +
                                " waypoints for " + std::to_string(knot_times.size()) +
                                " knot times");
  std::vector<double> xs(waypoints.size()), ys(waypoints.size());
  for (std::size_t i = 0; i < waypoints.size(); ++i)
  {
    xs[i] = waypoints[i].x();
    ys[i] = waypoints[i].y();
  }
  return SplineTrajectory(fitClampedCubicSpline(knot_times, xs),
                          fitClampedCubicSpline(knot_times, ys), final_heading);
}

}  // namespace diff_drive_nav
