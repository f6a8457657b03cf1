// The simulator's mode wheels: the true wheels' turn between two messages is spread evenly over
// the physics steps of one message period (core/wheel_turn_spread.h).
#include <gtest/gtest.h>

#include <stdexcept>

#include "diff_drive_nav/core/wheel_turn_spread.h"

namespace diff_drive_nav
{
namespace
{
/// A physics step of about the simulator's 400 Hz that is exact in binary [s].
constexpr double kDt = 1.0 / 256.0;
/// Shares of a turn summed back up: a few roundings [rad].
constexpr double kRoundOff = 1e-12;

TEST(WheelTurnSpread, TheFirstMessageOnlySetsTheReference)
{
  WheelTurnSpread spread(kDt);
  EXPECT_EQ(spread.stepsLeft(), 0);
  spread.report({5.0, -3.0}, 1.0);  // the wheels have turned before: no jump
  EXPECT_EQ(spread.stepsLeft(), 0);
  const WheelSpeeds speeds = spread.next(kDt);
  EXPECT_EQ(speeds.right, 0.0);
  EXPECT_EQ(speeds.left, 0.0);
}

TEST(WheelTurnSpread, ATurnIsSpreadEvenlyOverTheMessagePeriod)
{
  WheelTurnSpread spread(kDt);
  spread.report({0.0, 0.0}, 0.0);
  spread.report({0.08, 0.04}, 8 * kDt);  // 8 steps of messages
  EXPECT_EQ(spread.stepsLeft(), 8);
  double right = 0.0, left = 0.0;
  for (int i = 0; i < 8; ++i)
  {
    const WheelSpeeds speeds = spread.next(kDt);
    EXPECT_NEAR(speeds.right, 0.01 / kDt, kRoundOff / kDt) << "step " << i;
    EXPECT_NEAR(speeds.left, 0.005 / kDt, kRoundOff / kDt) << "step " << i;
    right += speeds.right * kDt;
    left += speeds.left * kDt;
  }
  EXPECT_NEAR(right, 0.08, kRoundOff);
  EXPECT_NEAR(left, 0.04, kRoundOff);
  EXPECT_EQ(spread.next(kDt).right, 0.0) << "all of it applied: nothing more";
}

TEST(WheelTurnSpread, WhatIsPendingJoinsTheNextTurnAndPeriodsAreBounded)
{
  WheelTurnSpread spread(kDt);
  spread.report({0.0, 0.0}, 0.0);
  spread.report({0.04, 0.0}, 4 * kDt);
  spread.next(kDt);                     // 0.01 applied, 0.03 pending
  spread.report({0.05, 0.0}, 6 * kDt);  // 0.01 more, over 2 steps
  EXPECT_EQ(spread.stepsLeft(), 2);
  EXPECT_NEAR(spread.next(kDt).right * kDt, 0.02, kRoundOff);
  EXPECT_NEAR(spread.next(kDt).right * kDt, 0.02, kRoundOff);
  // A gap of 10 s: the turn goes over kMaxSpreadPeriod, not 10 s.
  spread.report({1.05, 0.0}, 10.0);
  EXPECT_EQ(spread.stepsLeft(), 26);  // round(0.1 s / kDt)
  // A stamp that did not advance: one step.
  WheelTurnSpread same(kDt);
  same.report({0.0, 0.0}, 1.0);
  same.report({0.01, 0.0}, 1.0);
  EXPECT_EQ(same.stepsLeft(), 1);
  EXPECT_THROW(WheelTurnSpread(0.0), std::invalid_argument);
}

}  // namespace
}  // namespace diff_drive_nav
