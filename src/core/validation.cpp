#include "diff_drive_nav/core/validation.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace diff_drive_nav
{
namespace
{
std::string boundText(double bound, const std::string& bound_name)
{
  return bound_name.empty() ? formatNumber(bound) : bound_name + " = " + formatNumber(bound);
}
}  // namespace

std::string formatNumber(double value)
{
  std::ostringstream text;
  text << value;
  return text.str();
}

void throwRuleBroken(const std::string& name, double value, const std::string& rule)
{
  throw std::invalid_argument(name + " = " + formatNumber(value) + ": must be " + rule);
}

void requirePositive(const std::string& name, double value)
{
  if (!std::isfinite(value) || value <= 0.0)
    throwRuleBroken(name, value, "> 0");
}

void requireNonNegative(const std::string& name, double value)
{
  if (!std::isfinite(value) || value < 0.0)
    throwRuleBroken(name, value, ">= 0");
}

void requireAtLeast(const std::string& name, double value, double minimum,
                    const std::string& minimum_name)
{
  if (!std::isfinite(value) || value < minimum)
    throwRuleBroken(name, value, ">= " + boundText(minimum, minimum_name));
}

void requireAtMost(const std::string& name, double value, double maximum,
                   const std::string& maximum_name)
{
  if (!std::isfinite(value) || value > maximum)
    throwRuleBroken(name, value, "<= " + boundText(maximum, maximum_name));
}

void requireAbove(const std::string& name, double value, double minimum,
                  const std::string& minimum_name)
{
  if (!std::isfinite(value) || value <= minimum)
    throwRuleBroken(name, value, "> " + boundText(minimum, minimum_name));
}

void requireBelow(const std::string& name, double value, double maximum,
                  const std::string& maximum_name)
{
  if (!std::isfinite(value) || value >= maximum)
    throwRuleBroken(name, value, "< " + boundText(maximum, maximum_name));
}

void requireFinite(const std::string& names, const Pose2D& pose)
{
  if (!isFinite(pose))
    throw std::invalid_argument(names + " = (" + formatNumber(pose.x) + ", " +
                                formatNumber(pose.y) + ", " + formatNumber(pose.theta) +
                                "): must be finite");
}

void requireDifferent(const std::string& name, const std::string& value,
                      const std::string& other_name, const std::string& other_value)
{
  if (value == other_value)
    throw std::invalid_argument(name + " = '" + value + "': must differ from " + other_name);
}

void requireInRange(const std::string& name, double value, double lower, double upper,
                    Bound lower_bound, Bound upper_bound)
{
  const bool above = lower_bound == Bound::kClosed ? value >= lower : value > lower;
  const bool below = upper_bound == Bound::kClosed ? value <= upper : value < upper;
  if (!std::isfinite(value) || !above || !below)
    throwRuleBroken(name, value,
                    std::string("in ") + (lower_bound == Bound::kClosed ? "[" : "(") +
                        formatNumber(lower) + ", " + formatNumber(upper) +
                        (upper_bound == Bound::kClosed ? "]" : ")"));
}

void requireNonEmpty(const std::string& name, const std::string& value, const std::string& what)
{
  if (value.empty())
    throw std::invalid_argument(name + " is empty: must name " + what);
}

}  // namespace diff_drive_nav
