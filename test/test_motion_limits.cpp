#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "diff_drive_nav/core/command_watchdog.h"
#include "diff_drive_nav/core/motion_limits.h"

namespace diff_drive_nav
{
namespace
{
constexpr double kTolerance = 1e-12;

TEST(AccelerationLimits, OffPassesTheTargetThrough)
{
  const Twist2D limited = limitAcceleration({0.5, -2.0}, {0.0, 0.0}, AccelerationLimits(), 0.01);
  EXPECT_EQ(limited.v, 0.5);
  EXPECT_EQ(limited.omega, -2.0);
}

TEST(AccelerationLimits, LinearLimitRampsV)
{
  const AccelerationLimits limits{1.0, 0.0};
  Twist2D twist;
  for (int k = 0; k < 10; ++k)
    twist = limitAcceleration({0.5, 0.0}, twist, limits, 0.01);
  EXPECT_NEAR(twist.v, 0.1, kTolerance);  // 1 m/s^2 for 0.1 s
  for (int k = 0; k < 100; ++k)
    twist = limitAcceleration({0.5, 0.0}, twist, limits, 0.01);
  EXPECT_NEAR(twist.v, 0.5, kTolerance);  // reached, and not passed
}

TEST(AccelerationLimits, CommonFactorKeepsTheCurvatureFromRest)
{
  // omega's limit is the tighter one here; v is slowed by the same factor.
  const AccelerationLimits limits{10.0, 1.0};
  const Twist2D twist = limitAcceleration({0.3, 0.5}, {0.0, 0.0}, limits, 0.1);
  EXPECT_NEAR(twist.omega, 0.1, kTolerance);
  EXPECT_NEAR(twist.omega / twist.v, 0.5 / 0.3, 1e-9);
}

TEST(AccelerationLimits, BrakingIsLimitedToo)
{
  const AccelerationLimits limits{0.5, 0.0};
  const Twist2D twist = limitAcceleration({0.0, 0.0}, {0.4, 0.0}, limits, 0.2);
  EXPECT_NEAR(twist.v, 0.3, kTolerance);
}

TEST(AccelerationLimits, RejectsNegativeLimits)
{
  EXPECT_THROW((AccelerationLimits{-1.0, 0.0}.validate()), std::invalid_argument);
  EXPECT_THROW((AccelerationLimits{0.0, NAN}.validate()), std::invalid_argument);
  EXPECT_NO_THROW(AccelerationLimits().validate());
}

TEST(CommandWatchdog, ExpiredUntilTheFirstCommand)
{
  CommandWatchdog watchdog(0.5);
  EXPECT_TRUE(watchdog.expired(10.0));
  EXPECT_FALSE(watchdog.justExpired(10.0)) << "no command yet: nothing timed out";
  watchdog.feed(10.0);
  EXPECT_FALSE(watchdog.expired(10.4));
  EXPECT_TRUE(watchdog.expired(10.6));
}

TEST(CommandWatchdog, ReportsEachTimeoutOnce)
{
  CommandWatchdog watchdog(0.5);
  watchdog.feed(0.0);
  EXPECT_FALSE(watchdog.justExpired(0.3));
  EXPECT_TRUE(watchdog.justExpired(0.6));
  EXPECT_FALSE(watchdog.justExpired(0.7));
  watchdog.feed(1.0);
  EXPECT_FALSE(watchdog.justExpired(1.2));
  EXPECT_TRUE(watchdog.justExpired(1.8));
}

}  // namespace
}  // namespace diff_drive_nav
