/// \file
/// The checks behind every parameter rule of the package, with one wording:
/// "<name> = <value>: must be <rule>" (numbers without trailing zeros: "rate = 0: must be > 0",
/// "alpha = 1.5: must be in [0, 1]") and "<name> is empty: must name <what>". Each throws
/// std::invalid_argument; a non-finite number breaks every numeric rule.
#pragma once

#include <initializer_list>
#include <stdexcept>
#include <string>

#include "diff_drive_nav/core/types.h"

namespace diff_drive_nav
{
/// A number as the messages print it: 6 significant digits like printf's %g, no trailing zeros
/// (2, 0.5, 1e-06, inf, nan).
std::string formatNumber(double value);

/// Throws std::invalid_argument("<name> = <value>: must be <rule>").
[[noreturn]] void throwRuleBroken(const std::string& name, double value, const std::string& rule);

/// value > 0 and finite: "<name> = <value>: must be > 0".
void requirePositive(const std::string& name, double value);

/// value >= 0 and finite: "<name> = <value>: must be >= 0".
void requireNonNegative(const std::string& name, double value);

/// value >= minimum and finite: "<name> = <value>: must be >= <minimum>"; with minimum_name
/// the bound is named, "must be >= <minimum_name> = <minimum>".
void requireAtLeast(const std::string& name, double value, double minimum,
                    const std::string& minimum_name = "");

/// value <= maximum and finite: "<name> = <value>: must be <= <maximum>" (or the named bound).
void requireAtMost(const std::string& name, double value, double maximum,
                   const std::string& maximum_name = "");

/// value > minimum and finite: "<name> = <value>: must be > <minimum>" (or the named bound,
/// "must be > k_rho = 3"), for a rule whose bound itself is not allowed.
void requireAbove(const std::string& name, double value, double minimum,
                  const std::string& minimum_name = "");

/// value < maximum and finite: "<name> = <value>: must be < <maximum>" (or the named bound,
/// "k_beta = 0.5: must be < 0").
void requireBelow(const std::string& name, double value, double maximum,
                  const std::string& maximum_name = "");

/// Every coordinate of pose finite: "<names> = (<x>, <y>, <theta>): must be finite", names the
/// parameters of the pose ("x, y, theta").
void requireFinite(const std::string& names, const Pose2D& pose);

/// Two string parameters that must differ (e.g. two frames of one transform chain):
/// "<name> = '<value>': must differ from <other_name>".
void requireDifferent(const std::string& name, const std::string& value,
                      const std::string& other_name, const std::string& other_value);

/// Whether a bound of a range belongs to it.
enum class Bound
{
  kClosed,  ///< The bound itself is allowed: [ or ]
  kOpen     ///< Only values strictly inside: ( or )
};

/// lower <= value <= upper (or < for an open bound), finite:
/// "<name> = <value>: must be in [<lower>, <upper>]" ("(" / ")" for open bounds).
void requireInRange(const std::string& name, double value, double lower, double upper,
                    Bound lower_bound = Bound::kClosed, Bound upper_bound = Bound::kClosed);

/// value is not empty: "<name> is empty: must name <what>" (what e.g. "a frame", "a topic").
void requireNonEmpty(const std::string& name, const std::string& value, const std::string& what);

/// The value of choices whose toString() is name: the one parse function behind every enum
/// parameter (ControlMode, the simulator's mode, the motor driver's backend).
/// \throws std::invalid_argument("<parameter> = '<name>': must be one of <a>, <b>, ...")
template <typename Enum>
Enum parseChoice(const std::string& parameter, const std::string& name,
                 std::initializer_list<Enum> choices)
{
  std::string names;
  for (const Enum choice : choices)
  {
    if (toString(choice) == name)
      return choice;
    names += (names.empty() ? "" : ", ") + toString(choice);
  }
  throw std::invalid_argument(parameter + " = '" + name + "': must be one of " + names);
}

}  // namespace diff_drive_nav
