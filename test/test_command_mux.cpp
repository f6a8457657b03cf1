#include <gtest/gtest.h>

#include "expect_rejected.h"

#include <limits>
#include <stdexcept>
#include <string>

#include "diff_drive_nav/core/command_mux.h"

namespace diff_drive_nav
{
namespace
{
constexpr CommandSource kTeleop = CommandSource::kTeleop;
constexpr CommandSource kAutonomy = CommandSource::kAutonomy;
constexpr CommandSource kNone = CommandSource::kNone;

/// Defaults: teleop_timeout 1.0 s, autonomy_timeout 0.5 s.
CommandMux defaultMux()
{
  return CommandMux(CommandMuxParams());
}

TEST(CommandMux, StartsWithNobodyInCharge)
{
  CommandMux mux = defaultMux();
  EXPECT_EQ(mux.activeSource(), kNone);
  const MuxDecision decision = mux.tick(0.0);
  EXPECT_FALSE(decision.source_changed);
  EXPECT_FALSE(decision.send_stop);
}

TEST(CommandMux, AutonomyAloneIsForwarded)
{
  CommandMux mux = defaultMux();
  const MuxDecision first = mux.offer(kAutonomy, 0.0);
  EXPECT_TRUE(first.forward);
  EXPECT_TRUE(first.source_changed);
  EXPECT_EQ(mux.activeSource(), kAutonomy);
  const MuxDecision second = mux.offer(kAutonomy, 0.05);
  EXPECT_TRUE(second.forward);
  EXPECT_FALSE(second.source_changed);
}

TEST(CommandMux, TeleopTakesOverAtOnceAndAutonomyIsDropped)
{
  CommandMux mux = defaultMux();
  mux.offer(kAutonomy, 0.0);
  const MuxDecision teleop = mux.offer(kTeleop, 0.1);
  EXPECT_TRUE(teleop.forward);
  EXPECT_TRUE(teleop.source_changed);
  EXPECT_FALSE(teleop.send_stop);
  EXPECT_EQ(mux.activeSource(), kTeleop);
  // Autonomy keeps publishing while teleop is alive: dropped, teleop stays in charge.
  for (double t = 0.15; t < 1.1; t += 0.05)
  {
    const MuxDecision autonomy = mux.offer(kAutonomy, t);
    EXPECT_FALSE(autonomy.forward) << "t = " << t;
    EXPECT_EQ(mux.activeSource(), kTeleop) << "t = " << t;
  }
}

TEST(CommandMux, AutonomyResumesAfterTheTeleopTimeout)
{
  CommandMux mux = defaultMux();
  mux.offer(kTeleop, 2.0);
  EXPECT_FALSE(mux.offer(kAutonomy, 2.9).forward);  // 0.9 s of silence: teleop still alive
  EXPECT_FALSE(mux.offer(kAutonomy, 3.0).forward);  // exactly the timeout: still alive
  const MuxDecision resumed = mux.offer(kAutonomy, 3.05);
  EXPECT_TRUE(resumed.forward);
  EXPECT_TRUE(resumed.source_changed);
  EXPECT_FALSE(resumed.send_stop);  // autonomy takes over, no stop in between
  EXPECT_EQ(mux.activeSource(), kAutonomy);
}

TEST(CommandMux, TickHandsOverToALiveAutonomyWithoutAStop)
{
  CommandMux mux = defaultMux();
  mux.offer(kTeleop, 0.0);
  mux.offer(kAutonomy, 0.9);
  const MuxDecision decision = mux.tick(1.2);
  EXPECT_TRUE(decision.source_changed);
  EXPECT_FALSE(decision.send_stop);
  EXPECT_FALSE(decision.forward);
  EXPECT_EQ(mux.activeSource(), kAutonomy);
}

TEST(CommandMux, SilenceOfEveryoneStopsTheRobotOnce)
{
  CommandMux mux = defaultMux();
  mux.offer(kTeleop, 0.0);
  EXPECT_FALSE(mux.tick(0.9).send_stop);
  const MuxDecision lapsed = mux.tick(1.1);
  EXPECT_TRUE(lapsed.source_changed);
  EXPECT_TRUE(lapsed.send_stop);
  EXPECT_EQ(mux.activeSource(), kNone);
  const MuxDecision later = mux.tick(1.2);
  EXPECT_FALSE(later.source_changed);
  EXPECT_FALSE(later.send_stop);
}

TEST(CommandMux, AutonomyLosesControlAfterItsOwnTimeout)
{
  CommandMux mux = defaultMux();
  mux.offer(kAutonomy, 0.0);
  mux.tick(0.5);
  EXPECT_EQ(mux.activeSource(), kAutonomy);
  EXPECT_TRUE(mux.tick(0.6).send_stop);
  EXPECT_EQ(mux.activeSource(), kNone);
}

TEST(CommandMux, TeleopAfterAnotherSilenceTakesOverAgain)
{
  CommandMux mux = defaultMux();
  mux.offer(kTeleop, 0.0);
  mux.offer(kAutonomy, 1.5);
  ASSERT_EQ(mux.activeSource(), kAutonomy);
  EXPECT_TRUE(mux.offer(kTeleop, 1.6).forward);
  EXPECT_EQ(mux.activeSource(), kTeleop);
}

TEST(CommandMux, TheTimeoutsAreParameters)
{
  CommandMuxParams params;
  params.teleop_timeout = 0.2;
  CommandMux mux(params);
  mux.offer(kTeleop, 0.0);
  EXPECT_FALSE(mux.offer(kAutonomy, 0.15).forward);
  EXPECT_TRUE(mux.offer(kAutonomy, 0.25).forward);
}

TEST(CommandMux, RejectsACommandOfNobody)
{
  CommandMux mux = defaultMux();
  EXPECT_THROW(mux.offer(kNone, 0.0), std::invalid_argument);
}

TEST(CommandSourceNames, AreThePublishedStrings)
{
  EXPECT_EQ(toString(kNone), "none");
  EXPECT_EQ(toString(kTeleop), "teleop");
  EXPECT_EQ(toString(kAutonomy), "autonomy");
}

TEST(CommandMuxParams, DefaultsAreValid)
{
  EXPECT_NO_THROW(CommandMuxParams().validate());
}

TEST(CommandMuxParams, RejectsNonPositiveOrNonFiniteValues)
{
  CommandMuxParams params;
  params.teleop_timeout = 0.0;
  expectRejected(params, "teleop_timeout");
  params = CommandMuxParams();
  params.autonomy_timeout = -1.0;
  expectRejected(params, "autonomy_timeout");
  params = CommandMuxParams();
  params.rate = std::numeric_limits<double>::quiet_NaN();
  expectRejected(params, "rate");
}

TEST(CommandMuxParams, TheMuxRefusesInvalidParameters)
{
  CommandMuxParams params;
  params.teleop_timeout = -0.5;
  EXPECT_THROW(CommandMux mux(params), std::invalid_argument);
}

}  // namespace
}  // namespace diff_drive_nav
