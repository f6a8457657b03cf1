/// \file
/// The motor driver's health for /diagnostics: what it measured over one diagnostics period,
/// and the verdict OK / WARN / ERROR with the reason (ROS-free, unit-tested).
#pragma once

#include <string>

namespace diff_drive_nav
{
/// The levels of diagnostic_msgs/DiagnosticStatus, in order of severity.
enum class HealthLevel
{
  kOk = 0,
  kWarn = 1,
  kError = 2,
};

/// A verdict: the worst level found and every reason for it, joined by "; ".
struct HealthReport
{
  HealthLevel level = HealthLevel::kOk;
  std::string message;
};

/// Adds a reason to the report: its level becomes the worse of both, the reason is joined to
/// the message by "; " (the assessments of every node build their reports this way).
void addReason(HealthReport& report, HealthLevel level, const std::string& reason);

/// The text of a reason: a printf pattern with up to two figures (%f and the like).
std::string formatReason(const char* pattern, double a, double b = 0.0);

/// What the driver saw over the last diagnostics period.
struct DriverHealth
{
  bool has_encoder = false;           ///< Any encoder data since the start
  double encoder_age = 0.0;           ///< Since the last encoder data [s]
  double encoder_rate = 0.0;          ///< Encoder samples per second over the period [Hz]
  bool watchdog_expired = false;      ///< No cmd_vel for cmd_timeout: set-points held at zero
  bool stopped_while_moving = false;  ///< ... and the last cmd_vel before it was not zero
  double command_age = 0.0;           ///< Since the last cmd_vel [s]
  double saturated_share = 0.0;       ///< Share of control steps with a wheel at the voltage limit
  bool commanded = false;             ///< A non-zero set-point during the period
  std::string link;                   ///< The backend's status line (frames, errors, connection)
};

/// Where the verdicts change; the defaults are documented choices, not tuning.
struct DriverHealthLimits
{
  double encoder_timeout = 0.25;   ///< Older encoder data: ERROR (the driver's encoder_timeout) [s]
  double min_encoder_rate = 20.0;  ///< Slower encoder data: WARN [Hz]
  /// A wheel at the voltage limit in at least this share of the steps of a period with a
  /// set-point: WARN (the loop cannot follow; short saturation while accelerating is normal).
  double saturation_share = 0.9;
  /// A watchdog stop while moving stays a WARN this long after the last cmd_vel, then the
  /// driver counts as idle [s].
  double watchdog_warning = 10.0;
};

/// The verdict on one period. OK says "driving" (a non-zero set-point), "stopped" (cmd_vel
/// arrives, zero) or "idle" (no cmd_vel: the watchdog holds zero); WARN and ERROR name every
/// problem.
HealthReport assessDriver(const DriverHealth& health, const DriverHealthLimits& limits);

}  // namespace diff_drive_nav
