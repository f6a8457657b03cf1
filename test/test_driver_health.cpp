// The motor driver's /diagnostics verdicts (core/driver_health.h).
#include <gtest/gtest.h>

#include "diff_drive_nav/core/driver_health.h"
#include "expect_health.h"

namespace diff_drive_nav
{
namespace
{
DriverHealth healthy()
{
  DriverHealth h;
  h.has_encoder = true;
  h.encoder_age = 0.01;
  h.encoder_rate = 100.0;
  h.link = "serial /dev/ttyUSB0 connected";
  return h;
}

TEST(DriverHealth, DrivingAndIdleAreOk)
{
  DriverHealth h = healthy();
  h.commanded = true;
  h.saturated_share = 0.3;  // accelerating
  EXPECT_TRUE(reportIs(assessDriver(h, {}), HealthLevel::kOk, "driving"));
  h.commanded = false;  // zero commands arrive
  EXPECT_TRUE(reportIs(assessDriver(h, {}), HealthLevel::kOk, "stopped"));
  h.watchdog_expired = true;  // idle: no cmd_vel, the watchdog holds zero
  EXPECT_TRUE(reportIs(assessDriver(h, {}), HealthLevel::kOk, "idle"));
}

TEST(DriverHealth, MissingOrStaleEncoderDataIsAnErrorNamingTheLink)
{
  DriverHealth h = healthy();
  h.has_encoder = false;
  const HealthReport report = assessDriver(h, {});
  EXPECT_TRUE(reportSays(report, HealthLevel::kError, "no encoder data yet"));
  EXPECT_TRUE(reportSays(report, HealthLevel::kError, "/dev/ttyUSB0"));

  h = healthy();
  h.encoder_age = 0.26;  // just past encoder_timeout 0.25 s
  EXPECT_TRUE(reportSays(assessDriver(h, {}), HealthLevel::kError, "no encoder data for 0.26 s"));
  h.encoder_age = 0.24;
  EXPECT_EQ(assessDriver(h, {}).level, HealthLevel::kOk);
}

TEST(DriverHealth, SlowEncoderDataIsAWarning)
{
  DriverHealth h = healthy();
  h.encoder_rate = 19.0;
  EXPECT_TRUE(reportSays(assessDriver(h, {}), HealthLevel::kWarn, "19.0 Hz, below 20.0 Hz"));
  h.encoder_rate = 21.0;
  EXPECT_EQ(assessDriver(h, {}).level, HealthLevel::kOk);
}

TEST(DriverHealth, WatchdogStopWhileMovingIsAWarning)
{
  DriverHealth h = healthy();
  h.watchdog_expired = true;
  h.stopped_while_moving = true;
  h.command_age = 0.7;
  EXPECT_TRUE(
      reportSays(assessDriver(h, {}), HealthLevel::kWarn, "no cmd_vel for 0.70 s while moving"));
  h.command_age = 10.1;  // long ago: idle
  EXPECT_TRUE(reportIs(assessDriver(h, {}), HealthLevel::kOk, "idle"));
}

TEST(DriverHealth, LastingSaturationIsAWarningOnlyWithASetPoint)
{
  DriverHealth h = healthy();
  h.saturated_share = 0.95;
  EXPECT_EQ(assessDriver(h, {}).level, HealthLevel::kOk);  // nothing commanded
  h.commanded = true;
  EXPECT_TRUE(reportSays(assessDriver(h, {}), HealthLevel::kWarn, "95 %"));
}

TEST(DriverHealth, EveryProblemIsNamedAndTheWorstLevelWins)
{
  DriverHealth h = healthy();
  h.encoder_age = 1.0;
  h.watchdog_expired = true;
  h.stopped_while_moving = true;
  h.command_age = 2.0;
  const HealthReport report = assessDriver(h, {});
  EXPECT_TRUE(reportSays(report, HealthLevel::kError, "no encoder data for 1.00 s"));
  EXPECT_TRUE(reportSays(report, HealthLevel::kError, "; no cmd_vel for 2.00 s"));
}

}  // namespace
}  // namespace diff_drive_nav
