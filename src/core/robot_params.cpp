#include "diff_drive_nav/core/robot_params.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace diff_drive_nav
{
namespace
{
[[noreturn]] void throwRuleBroken(const std::string& name, double value, const std::string& rule)
{
  std::ostringstream message;
  message << name << " = " << value << ": must be " << rule;
  throw std::invalid_argument(message.str());
}
}  // namespace

void requirePositive(const std::string& name, double value)
{
  if (!std::isfinite(value) || value <= 0.0)
    throwRuleBroken(name, value, "a finite number > 0");
}

void requireNonNegative(const std::string& name, double value)
{
  if (!std::isfinite(value) || value < 0.0)
    throwRuleBroken(name, value, "a finite number >= 0");
}

void RobotParams::validate() const
{
  requirePositive("wheel_radius", wheel_radius);
  requirePositive("wheel_separation", wheel_separation);
  requirePositive("robot_radius", robot_radius);
  requirePositive("max_linear_speed", max_linear_speed);
  requirePositive("max_angular_speed", max_angular_speed);
  requirePositive("max_wheel_speed", max_wheel_speed);
  if (2.0 * robot_radius < wheel_separation)
  {
    std::ostringstream message;
    message << "robot_radius = " << robot_radius
            << ": must enclose the wheels, >= wheel_separation / 2 = " << 0.5 * wheel_separation;
    throw std::invalid_argument(message.str());
  }
}

}  // namespace diff_drive_nav
