#include "diff_drive_nav/core/simulator_params.h"

#include <stdexcept>

#include "diff_drive_nav/core/validation.h"

namespace diff_drive_nav
{
namespace
{
/// Below this the unicycle steps are too coarse for the motor time constants [Hz].
constexpr double kMinPhysicsRate = 200.0;
/// The calibration errors are relative: |error| below this.
constexpr double kMaxCalibrationError = 0.5;
}  // namespace

std::string toString(SimulatorMode mode)
{
  static const char* const kNames[] = {"motors", "ideal", "wheels"};  // in declaration order
  return kNames[static_cast<int>(mode)];
}

SimulatorMode parseSimulatorMode(const std::string& name)
{
  return parseChoice("mode", name,
                     {SimulatorMode::kMotors, SimulatorMode::kIdeal, SimulatorMode::kWheels});
}

void SimulatorParams::validate() const
{
  requireFinite("x, y, theta", initial_pose);
  requireAtLeast("physics_rate", physics_rate, kMinPhysicsRate);
  requirePositive("wheel_state_rate", wheel_state_rate);
  requireAtMost("wheel_state_rate", wheel_state_rate, physics_rate, "physics_rate");
  requirePositive("ground_truth_rate", ground_truth_rate);
  requirePositive("trail_rate", trail_rate);
  requirePositive("trail_spacing", trail_spacing);
  requireAtLeast("trail_max_poses", trail_max_poses, 2);
  requirePositive("real_time_factor", real_time_factor);
  requirePositive("wheel_cmd_timeout", wheel_cmd_timeout);
  requirePositive("cmd_timeout", cmd_timeout);
  requireNonNegative("lockstep_lead", lockstep_lead);
  requireNonNegative("controller_lockstep_lead", controller_lockstep_lead);
  requireNonEmpty("map_frame", map_frame, "a frame");
  requireNonEmpty("odom_frame", odom_frame, "a frame");
  requireNonEmpty("base_frame", base_frame, "a frame");
  simulation.validate();
  laser.validate();
  requireAtMost("laser_rate", laser.rate, physics_rate, "physics_rate");
  requireFinite("laser_x, laser_y, laser_yaw", laser_mount);
  requireNonEmpty("laser_frame", laser_frame, "a frame");
  for (const Obstacle& obstacle : obstacles)
    obstacle.validate();
  requireInRange("wheel_radius_error", wheel_radius_error, -kMaxCalibrationError,
                 kMaxCalibrationError, Bound::kOpen, Bound::kOpen);
  requireInRange("wheel_separation_error", wheel_separation_error, -kMaxCalibrationError,
                 kMaxCalibrationError, Bound::kOpen, Bound::kOpen);
}

}  // namespace diff_drive_nav
