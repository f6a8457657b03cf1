#include "diff_drive_nav/core/obstacles.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "diff_drive_nav/core/robot_params.h"
#include "diff_drive_nav/core/validation.h"

namespace diff_drive_nav
{
namespace
{
constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// A point or direction expressed in the obstacle's own frame (centre at 0, box axes).
struct Local
{
  double x, y;
};

Local toLocalPoint(const Obstacle& obstacle, double x, double y)
{
  const double c = std::cos(obstacle.pose.theta), s = std::sin(obstacle.pose.theta);
  const double dx = x - obstacle.pose.x, dy = y - obstacle.pose.y;
  return {c * dx + s * dy, -s * dx + c * dy};
}

double rayToCircle(const Obstacle& circle, double x, double y, double angle)
{
  // |p + t u - c|^2 = r^2 with |u| = 1: t^2 + 2 b t + q = 0.
  const double px = x - circle.pose.x, py = y - circle.pose.y;
  const double b = px * std::cos(angle) + py * std::sin(angle);
  const double q = px * px + py * py - circle.radius * circle.radius;
  if (q <= 0.0)
    return 0.0;
  const double discriminant = b * b - q;
  if (discriminant < 0.0 || b > 0.0)
    return kInfinity;  // misses, or the circle is behind the origin
  return -b - std::sqrt(discriminant);
}

double rayToBox(const Obstacle& box, double x, double y, double angle)
{
  // Slab method in the box frame: the ray is inside the box for t in [t_enter, t_leave].
  const Local p = toLocalPoint(box, x, y);
  const double direction = angle - box.pose.theta;
  const double origin[2] = {p.x, p.y};
  const double step[2] = {std::cos(direction), std::sin(direction)};
  const double half[2] = {box.half_length, box.half_width};
  double t_enter = 0.0, t_leave = kInfinity;
  for (int axis = 0; axis < 2; ++axis)
  {
    if (step[axis] == 0.0)
    {
      if (std::abs(origin[axis]) > half[axis])
        return kInfinity;
      continue;
    }
    double t0 = (-half[axis] - origin[axis]) / step[axis];
    double t1 = (half[axis] - origin[axis]) / step[axis];
    if (t0 > t1)
      std::swap(t0, t1);
    t_enter = std::max(t_enter, t0);
    t_leave = std::min(t_leave, t1);
  }
  return t_enter <= t_leave ? t_enter : kInfinity;
}
}  // namespace

Obstacle Obstacle::circle(const std::string& id, double x, double y, double radius)
{
  Obstacle obstacle;
  obstacle.id = id;
  obstacle.shape = Shape::kCircle;
  obstacle.pose = {x, y, 0.0};
  obstacle.radius = radius;
  return obstacle;
}

Obstacle Obstacle::box(const std::string& id, const Pose2D& pose, double length, double width)
{
  Obstacle obstacle;
  obstacle.id = id;
  obstacle.shape = Shape::kBox;
  obstacle.pose = pose;
  obstacle.half_length = length / 2.0;
  obstacle.half_width = width / 2.0;
  return obstacle;
}

void Obstacle::validate() const
{
  const std::string name = "obstacle '" + id + "': ";
  requireFinite(name + "x, y, yaw", pose);
  if (shape == Shape::kCircle)
    requirePositive(name + "radius", radius);
  else
  {
    requirePositive(name + "length / 2", half_length);
    requirePositive(name + "width / 2", half_width);
  }
}

double rayDistance(const Obstacle& obstacle, double x, double y, double angle)
{
  return obstacle.shape == Obstacle::Shape::kCircle ? rayToCircle(obstacle, x, y, angle)
                                                    : rayToBox(obstacle, x, y, angle);
}

bool discOverlaps(const Obstacle& obstacle, double x, double y, double radius)
{
  if (obstacle.shape == Obstacle::Shape::kCircle)
    return std::hypot(x - obstacle.pose.x, y - obstacle.pose.y) <= obstacle.radius + radius;
  // The box point nearest to the disc's centre is the centre clamped to the box.
  const Local p = toLocalPoint(obstacle, x, y);
  const double nearest_x = std::clamp(p.x, -obstacle.half_length, obstacle.half_length);
  const double nearest_y = std::clamp(p.y, -obstacle.half_width, obstacle.half_width);
  return std::hypot(p.x - nearest_x, p.y - nearest_y) <= radius;
}

void ObstacleSet::add(const Obstacle& obstacle)
{
  obstacle.validate();
  remove(obstacle.id);
  obstacles_.push_back(obstacle);
}

bool ObstacleSet::remove(const std::string& id)
{
  const auto found = std::find_if(obstacles_.begin(), obstacles_.end(),
                                  [&id](const Obstacle& obstacle) { return obstacle.id == id; });
  if (found == obstacles_.end())
    return false;
  obstacles_.erase(found);
  return true;
}

double ObstacleSet::rayDistance(double x, double y, double angle) const
{
  double nearest = kInfinity;
  for (const Obstacle& obstacle : obstacles_)
    nearest = std::min(nearest, diff_drive_nav::rayDistance(obstacle, x, y, angle));
  return nearest;
}

bool ObstacleSet::discOverlaps(double x, double y, double radius) const
{
  return std::any_of(obstacles_.begin(), obstacles_.end(),
                     [&](const Obstacle& obstacle)
                     { return diff_drive_nav::discOverlaps(obstacle, x, y, radius); });
}

}  // namespace diff_drive_nav
