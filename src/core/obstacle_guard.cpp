#include "diff_drive_nav/core/obstacle_guard.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "diff_drive_nav/core/footprint.h"
#include "diff_drive_nav/core/robot_params.h"
#include "diff_drive_nav/core/validation.h"

namespace diff_drive_nav
{
namespace
{
constexpr double kInfinity = std::numeric_limits<double>::infinity();
/// The reference counts as stopped within this much path of its stop point [m]: with the
/// latency term the braking curve only approaches it exponentially (time constant: latency).
constexpr double kStopSlack = 0.01;

/// Halvings of a sample step when locating the first contact: 2^-12 of 9 mm is far below the
/// range noise.
constexpr int kBisections = 12;

/// How much closer than at the start a disc must come to a point it already holds before that
/// point blocks it [m] (about the range noise).
constexpr double kApproachSlack = 0.005;

/// A point near the path, and its distance from the disc's centre at the start.
struct NearPoint
{
  Point2D point;
  double start_distance;
};

/// Whether the disc at `pose` runs into a point. A point the disc already holds at the start
/// (the robot touched an obstacle, or was pushed against one) blocks only where the disc comes
/// closer to it: moving away from a contact is free. Otherwise such a point would block every
/// trajectory from here, the detours included, until range noise happened to move every one
/// of them out of the disc at once (held for about two minutes after a touch).
bool blocks(const std::vector<NearPoint>& points, const Pose2D& pose, double radius)
{
  return std::any_of(
      points.begin(), points.end(),
      [&](const NearPoint& near)
      {
        const double distance = std::hypot(near.point.x - pose.x, near.point.y - pose.y);
        return distance <= radius &&
               (near.start_distance > radius || distance < near.start_distance - kApproachSlack);
      });
}
/// Path length from the free pose at `free_t` to where the disc first touches a point, between
/// free_t and the blocked blocked_t: bisection, so that the result moves smoothly as the
/// reference moves (a result in whole samples would make the speed cap jump).
double blockedLength(const ReferenceTrajectory& trajectory, const Pose2D& free_pose, double free_t,
                     double blocked_t, double radius, const std::vector<NearPoint>& points)
{
  for (int i = 0; i < kBisections; ++i)
  {
    const double middle = 0.5 * (free_t + blocked_t);
    (blocks(points, trajectory.at(middle).pose, radius) ? blocked_t : free_t) = middle;
  }
  const Pose2D hit = trajectory.at(blocked_t).pose;
  return std::hypot(hit.x - free_pose.x, hit.y - free_pose.y);
}
}  // namespace

double stoppingDistance(double speed, double deceleration, double latency)
{
  return speed * latency + speed * speed / (2.0 * deceleration);
}

double speedToStopWithin(double distance, double deceleration, double latency)
{
  if (!(distance > 0.0))
    return 0.0;
  if (std::isinf(distance))
    return kInfinity;
  // The positive root of v^2 / (2 a) + v L - d = 0.
  return deceleration * (std::sqrt(latency * latency + 2.0 * distance / deceleration) - latency);
}

std::vector<Point2D> scanPoints(const Pose2D& laser, double angle_min, double angle_increment,
                                const std::vector<float>& ranges, double range_min,
                                double range_max)
{
  std::vector<Point2D> points;
  points.reserve(ranges.size());
  for (std::size_t i = 0; i < ranges.size(); ++i)
  {
    const double range = ranges[i];
    if (!std::isfinite(range) || range < range_min || range > range_max)
      continue;
    const double angle = laser.theta + angle_min + static_cast<double>(i) * angle_increment;
    points.push_back({laser.x + range * std::cos(angle), laser.y + range * std::sin(angle)});
  }
  return points;
}

std::vector<Point2D> unexplainedPoints(const std::vector<Point2D>& points, const OccupancyGrid* map,
                                       std::int8_t occupied_threshold, double tolerance)
{
  if (!map)
    return points;
  std::vector<Point2D> unexplained;
  std::copy_if(points.begin(), points.end(), std::back_inserter(unexplained),
               [&](const Point2D& point) {
                 return !discHitsObstacle(*map, point.x, point.y, tolerance, occupied_threshold);
               });
  return unexplained;
}

void markPoints(const std::vector<Point2D>& points, OccupancyGrid& grid)
{
  for (const Point2D& point : points)
  {
    CellIndex cell;
    if (grid.worldToCell(point.x, point.y, cell))
      grid.set(cell, kOccupiedCell);
  }
}

double freePathLength(const ReferenceTrajectory& trajectory, double t0, double horizon,
                      double radius, const std::vector<Point2D>& points, double time_step)
{
  const double duration = trajectory.duration();
  Pose2D previous = trajectory.at(std::clamp(t0, 0.0, duration)).pose;
  // Only points the disc can reach within the horizon matter (the path is no longer than it).
  std::vector<NearPoint> near;
  for (const Point2D& point : points)
  {
    const double distance = std::hypot(point.x - previous.x, point.y - previous.y);
    if (distance <= horizon + radius)
      near.push_back({point, distance});
  }
  if (near.empty())
    return kInfinity;
  double length = 0.0;
  double previous_t = std::clamp(t0, 0.0, duration);
  for (double t = previous_t;; t = std::min(t + time_step, duration))
  {
    const Pose2D pose = trajectory.at(t).pose;
    if (blocks(near, pose, radius))
      return length + blockedLength(trajectory, previous, previous_t, t, radius, near);
    length += std::hypot(pose.x - previous.x, pose.y - previous.y);
    previous = pose;
    previous_t = t;
    if (length >= horizon || t >= duration)
      return kInfinity;
  }
}

double ObstacleGuardParams::horizon(double max_speed) const
{
  return stoppingDistance(max_speed, deceleration, latency) + stop_distance + resume_distance;
}

void ObstacleGuardParams::validate(double max_linear_acceleration) const
{
  requirePositive("obstacle_deceleration", deceleration);
  if (max_linear_acceleration > 0.0)  // 0: no acceleration limit
    requireAtMost("obstacle_deceleration", deceleration, max_linear_acceleration,
                  "max_linear_acceleration");
  requireNonNegative("obstacle_latency", latency);
  requireNonNegative("obstacle_stop_distance", stop_distance);
  requireNonNegative("obstacle_corridor_margin", corridor_margin);
  requireNonNegative("obstacle_map_tolerance", map_tolerance);
  requirePositive("obstacle_resume_distance", resume_distance);
  requirePositive("replan_timeout", replan_timeout);
  requirePositive("scan_timeout", scan_timeout);
  requirePositive("obstacle_sample_time", sample_time);
  requireInRange("occupied_threshold", occupied_threshold, 1, 100);
}

std::string toString(GuardState state)
{
  switch (state)
  {
    case GuardState::kClear:
      return "clear";
    case GuardState::kSlowing:
      return "slowing";
    case GuardState::kStopped:
      return "stopped";
    case GuardState::kBlocked:
      return "blocked";
  }
  return "unknown";
}

ObstacleGuard::ObstacleGuard(const ObstacleGuardParams& params, double max_linear_acceleration)
    : params_(params)
{
  params_.validate(max_linear_acceleration);
}

double ObstacleGuard::update(double free_length, double time)
{
  const double room = free_length - params_.stop_distance;
  if (state_ == GuardState::kStopped || state_ == GuardState::kBlocked)
  {
    if (room < params_.resume_distance)
    {
      if (time - stopped_since_ > params_.replan_timeout)
        state_ = GuardState::kBlocked;
      // The last few millimetres of the braking curve, and no more: scan noise that frees some
      // room does not let the reference creep beyond its stop point.
      return speedToStopWithin(std::min(room, kStopSlack), params_.deceleration, params_.latency);
    }
    state_ = GuardState::kClear;  // the way is free again: drive on below
  }
  if (room <= kStopSlack)
  {
    state_ = GuardState::kStopped;
    stopped_since_ = time;
  }
  else
    state_ = std::isinf(free_length) ? GuardState::kClear : GuardState::kSlowing;
  return speedToStopWithin(room, params_.deceleration, params_.latency);
}

}  // namespace diff_drive_nav
