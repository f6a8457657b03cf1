#include "diff_drive_nav/core/diff_drive_simulation.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "diff_drive_nav/core/footprint.h"
#include "diff_drive_nav/core/kinematics.h"
#include "diff_drive_nav/core/validation.h"

namespace diff_drive_nav
{
void SimulationParams::validate() const
{
  robot.validate();
  motor.validate();
  encoder.validate();
  requireNonNegative("velocity_noise", velocity_noise);
  requireInRange("occupied_threshold", occupied_threshold, 1, 100);
}

DiffDriveSimulation::DiffDriveSimulation(const SimulationParams& params, const Pose2D& initial_pose)
    : params_(params),
      pose_(initial_pose),
      right_encoder_(params.encoder),
      left_encoder_(params.encoder),
      random_(params.seed)
{
  params_.validate();
}

OccupancyGrid closedWorld(const OccupancyGrid& map)
{
  if (map.width() == 0 || map.height() == 0)
    return map;
  // The ring's corner is one cell diagonally outwards along the map's own (rotated) axes.
  const double step = map.resolution();
  const double cos_theta = std::cos(map.origin().theta);
  const double sin_theta = std::sin(map.origin().theta);
  const Pose2D origin{map.origin().x - step * (cos_theta - sin_theta),
                      map.origin().y - step * (sin_theta + cos_theta), map.origin().theta};
  OccupancyGrid world(map.width() + 2, map.height() + 2, step, origin, kOccupiedCell);
  for (int row = 0; row < map.height(); ++row)
    for (int col = 0; col < map.width(); ++col)
    {
      const std::int8_t value = map.at({col, row});
      world.set({col + 1, row + 1}, value < 0 ? kOccupiedCell : value);
    }
  return world;
}

void DiffDriveSimulation::setMap(const OccupancyGrid& map)
{
  map_ = closedWorld(map);
  has_map_ = true;
}

bool DiffDriveSimulation::collides(const Pose2D& pose) const
{
  const double radius = params_.robot.robot_radius;
  return (has_map_ && discHitsObstacle(map_, pose.x, pose.y, radius, params_.occupied_threshold)) ||
         obstacles_.discOverlaps(pose.x, pose.y, radius);
}

void DiffDriveSimulation::stepMotors(const WheelVoltages& voltages, double dt)
{
  const MotorStep right = stepMotor(params_.motor, wheel_speeds_.right, voltages.right, dt);
  const MotorStep left = stepMotor(params_.motor, wheel_speeds_.left, voltages.left, dt);
  wheel_speeds_ = {right.speed, left.speed};
  right_encoder_.advance(right.angle, random_);
  left_encoder_.advance(left.angle, random_);
  // The forward kinematics are linear: applied to the exact angle increments they give the
  // step's arc length and turn.
  move(forwardKinematics(params_.robot.geometry(), {right.angle, left.angle}), dt);
}

void DiffDriveSimulation::stepTwist(const Twist2D& twist, double dt)
{
  wheel_speeds_ = inverseKinematics(params_.robot.geometry(), twist);
  right_encoder_.advance(wheel_speeds_.right * dt, random_);
  left_encoder_.advance(wheel_speeds_.left * dt, random_);
  move({twist.v * dt, twist.omega * dt}, dt);
}

void DiffDriveSimulation::move(const Twist2D& arc, double dt)
{
  Pose2D next = integrateUnicycle(pose_, arc, 1.0);
  const bool next_hits = collides(next);
  const bool blocked = next_hits && !collides(pose_);  // one already inside may move out
  if (blocked)
  {
    next = {pose_.x, pose_.y, integrateUnicycle(pose_, {0.0, arc.omega}, 1.0).theta};
    if (!in_collision_)
      ++contacts_;
  }
  in_collision_ = next_hits;  // pushing against a wall (or still inside one)
  twist_ = {blocked ? 0.0 : arc.v / dt, arc.omega / dt};
  pose_ = next;
}

WheelAngles DiffDriveSimulation::encoderPositions() const
{
  return {right_encoder_.position(), left_encoder_.position()};
}

WheelSpeeds DiffDriveSimulation::measuredWheelSpeeds()
{
  if (params_.velocity_noise <= 0.0)
    return wheel_speeds_;
  return {wheel_speeds_.right + params_.velocity_noise * gaussian_(random_),
          wheel_speeds_.left + params_.velocity_noise * gaussian_(random_)};
}

}  // namespace diff_drive_nav
