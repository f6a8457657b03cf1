#include "diff_drive_nav/core/driver_health.h"

#include <algorithm>
#include <cstdio>
#include <string>

namespace diff_drive_nav
{
std::string formatReason(const char* pattern, double a, double b)
{
  char text[200];
  std::snprintf(text, sizeof(text), pattern, a, b);
  return text;
}

void addReason(HealthReport& report, HealthLevel level, const std::string& reason)
{
  if (level > report.level)
    report.level = level;
  report.message += (report.message.empty() ? "" : "; ") + reason;
}

HealthReport assessDriver(const DriverHealth& health, const DriverHealthLimits& limits)
{
  HealthReport problems;
  if (!health.has_encoder)
    addReason(problems, HealthLevel::kError,
              "no encoder data yet, motors held at zero (" + health.link + ")");
  else if (health.encoder_age > limits.encoder_timeout)
    addReason(problems, HealthLevel::kError,
              formatReason("no encoder data for %.2f s, motors held at zero", health.encoder_age) +
                  " (" + health.link + ")");
  else if (health.encoder_rate < limits.min_encoder_rate)
    addReason(problems, HealthLevel::kWarn,
              formatReason("encoder data at %.1f Hz, below %.1f Hz", health.encoder_rate,
                           limits.min_encoder_rate));
  if (health.watchdog_expired && health.stopped_while_moving &&
      health.command_age < limits.watchdog_warning)
    addReason(problems, HealthLevel::kWarn,
              formatReason("no cmd_vel for %.2f s while moving: the watchdog stopped the motors",
                           health.command_age));
  if (health.commanded && health.saturated_share >= limits.saturation_share)
    addReason(
        problems, HealthLevel::kWarn,
        formatReason(
            "PI output at the voltage limit in %.0f %% of the steps: the wheels cannot follow",
            100.0 * health.saturated_share));
  if (problems.level != HealthLevel::kOk)
    return problems;
  return {HealthLevel::kOk,
          health.watchdog_expired ? "idle" : (health.commanded ? "driving" : "stopped")};
}

}  // namespace diff_drive_nav
