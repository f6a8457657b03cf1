// The motor driver's /diagnostics verdicts (core/driver_health.h).
#include <gtest/gtest.h>

#include "diff_drive_nav/core/driver_health.h"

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
  EXPECT_EQ(assessDriver(h, {}).level, HealthLevel::kOk);
  EXPECT_EQ(assessDriver(h, {}).message, "driving");
  h.commanded = false;  // zero commands arrive
  EXPECT_EQ(assessDriver(h, {}).level, HealthLevel::kOk);
  EXPECT_EQ(assessDriver(h, {}).message, "stopped");
  h.watchdog_expired = true;  // idle: no cmd_vel, the watchdog holds zero
  EXPECT_EQ(assessDriver(h, {}).level, HealthLevel::kOk);
  EXPECT_EQ(assessDriver(h, {}).message, "idle");
}

TEST(DriverHealth, MissingOrStaleEncoderDataIsAnErrorNamingTheLink)
{
  DriverHealth h = healthy();
  h.has_encoder = false;
  HealthReport report = assessDriver(h, {});
  EXPECT_EQ(report.level, HealthLevel::kError);
  EXPECT_NE(report.message.find("no encoder data yet"), std::string::npos) << report.message;
  EXPECT_NE(report.message.find("/dev/ttyUSB0"), std::string::npos) << report.message;

  h = healthy();
  h.encoder_age = 0.26;  // just past encoder_timeout 0.25 s
  report = assessDriver(h, {});
  EXPECT_EQ(report.level, HealthLevel::kError);
  EXPECT_NE(report.message.find("no encoder data for 0.26 s"), std::string::npos) << report.message;
  h.encoder_age = 0.24;
  EXPECT_EQ(assessDriver(h, {}).level, HealthLevel::kOk);
}

TEST(DriverHealth, SlowEncoderDataIsAWarning)
{
  DriverHealth h = healthy();
  h.encoder_rate = 19.0;
  const HealthReport report = assessDriver(h, {});
  EXPECT_EQ(report.level, HealthLevel::kWarn);
  EXPECT_NE(report.message.find("19.0 Hz, below 20.0 Hz"), std::string::npos) << report.message;
  h.encoder_rate = 21.0;
  EXPECT_EQ(assessDriver(h, {}).level, HealthLevel::kOk);
}

TEST(DriverHealth, WatchdogStopWhileMovingIsAWarning)
{
  DriverHealth h = healthy();
  h.watchdog_expired = true;
  h.stopped_while_moving = true;
  h.command_age = 0.7;
  const HealthReport report = assessDriver(h, {});
  EXPECT_EQ(report.level, HealthLevel::kWarn);
  EXPECT_NE(report.message.find("no cmd_vel for 0.70 s while moving"), std::string::npos)
      << report.message;
  h.command_age = 10.1;  // long ago: idle
  EXPECT_EQ(assessDriver(h, {}).level, HealthLevel::kOk);
  EXPECT_EQ(assessDriver(h, {}).message, "idle");
}

TEST(DriverHealth, LastingSaturationIsAWarningOnlyWithASetPoint)
{
  DriverHealth h = healthy();
  h.saturated_share = 0.95;
  EXPECT_EQ(assessDriver(h, {}).level, HealthLevel::kOk);  // nothing commanded
  h.commanded = true;
  const HealthReport report = assessDriver(h, {});
  EXPECT_EQ(report.level, HealthLevel::kWarn);
  EXPECT_NE(report.message.find("95 %"), std::string::npos) << report.message;
}

TEST(DriverHealth, EveryProblemIsNamedAndTheWorstLevelWins)
{
  DriverHealth h = healthy();
  h.encoder_age = 1.0;
  h.watchdog_expired = true;
  h.stopped_while_moving = true;
  h.command_age = 2.0;
  const HealthReport report = assessDriver(h, {});
  EXPECT_EQ(report.level, HealthLevel::kError);
  EXPECT_NE(report.message.find("no encoder data for 1.00 s"), std::string::npos);
  EXPECT_NE(report.message.find("; no cmd_vel for 2.00 s"), std::string::npos) << report.message;
}

}  // namespace
}  // namespace diff_drive_nav
