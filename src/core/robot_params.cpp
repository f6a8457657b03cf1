#include "diff_drive_nav/core/robot_params.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace diff_drive_nav
{
void RobotParams::validate() const
{
  requirePositive("wheel_radius", wheel_radius);
  requirePositive("wheel_separation", wheel_separation);
  requirePositive("robot_radius", robot_radius);
  requirePositive("max_linear_speed", max_linear_speed);
  requirePositive("max_angular_speed", max_angular_speed);
  requirePositive("max_wheel_speed", max_wheel_speed);
  // The circle must enclose the wheels.
  requireAtLeast("robot_radius", robot_radius, 0.5 * wheel_separation, "wheel_separation / 2");
}

}  // namespace diff_drive_nav
