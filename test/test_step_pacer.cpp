#include <gtest/gtest.h>

#include "expect_rejected.h"

#include <cmath>

#include "diff_drive_nav/core/step_pacer.h"

namespace diff_drive_nav
{
namespace
{
constexpr double kDt = 0.0025;        // the simulator's 400 Hz
constexpr double kStall = 0.6;        // kill -STOP for 0.6 s [s]
constexpr double kPoseTimeout = 0.5;  // config/controller.yaml

StepPacerParams params(bool follow_wall_clock, double real_time_factor = 1.0)
{
  StepPacerParams p;
  p.dt = kDt;
  p.real_time_factor = real_time_factor;
  p.max_steps_per_tick = 20;
  p.max_backlog = 0.1;
  p.follow_wall_clock = follow_wall_clock;
  return p;
}

/// A simulation loop on an injected wall clock: ticks every period, each running what is due.
struct Loop
{
  StepPacer pacer;
  double wall = 0.0;
  double last_step_time = 0.0;
  double largest_step = 0.0;  ///< Largest clock increment between consecutive steps [s]
  double skipped = 0.0, dropped = 0.0;

  explicit Loop(const StepPacerParams& p) : pacer(p, 0.0) {}

  void tickAt(double wall_now)
  {
    wall = wall_now;
    const PacerTick tick = pacer.tick(wall);
    skipped += tick.skipped;
    dropped += tick.dropped;
    for (int i = 0; i < tick.steps; ++i)
    {
      const double time = pacer.advance();
      largest_step = std::max(largest_step, time - last_step_time);
      last_step_time = time;
    }
  }
  void runFor(double duration, double period)
  {
    const double end = wall + duration;
    while (wall + period <= end + 1e-12)
      tickAt(wall + period);
  }
};

TEST(StepPacer, OnTimeTicksRunOneStepEach)
{
  Loop loop(params(true));
  for (int k = 1; k <= 400; ++k)
  {
    loop.tickAt(k * kDt + 1e-9);
    EXPECT_NEAR(loop.pacer.time(), k * kDt, 1e-9);
  }
  EXPECT_NEAR(loop.largest_step, kDt, 1e-12);
}

TEST(StepPacer, LateTicksAreCaughtUpWithoutLoss)
{
  // Ticks 20 ms apart (16 steps each at factor 2) lose nothing: the clock stays on the wall.
  Loop loop(params(true, 2.0));
  loop.runFor(3.0, 0.02);
  EXPECT_NEAR(loop.pacer.time(), 2.0 * loop.wall, kDt);
  EXPECT_EQ(loop.skipped, 0.0);
}

/// Without /clock the other nodes compare the simulator's stamps with the wall
/// clock. The old pacing re-anchored at the lagging simulated time, which stayed 0.57 s behind
/// for good ("pose 0.57 s old: robot stopped"); now the stall is skipped over.
TEST(StepPacer, FollowingTheWallClockStampsAreFreshSoonAfterAStall)
{
  Loop loop(params(true));
  loop.runFor(1.0, kDt);
  loop.tickAt(loop.wall + kStall);  // the process was stopped
  EXPECT_GT(loop.skipped, kStall - 0.1 - 20 * kDt - kDt);
  EXPECT_LT(loop.wall - loop.pacer.time(), 0.1 + kDt) << "the backlog left exceeds max_backlog";
  loop.runFor(0.05, kDt);  // 20 ticks, each catching up 19 steps of the backlog
  EXPECT_LT(std::abs(loop.wall - loop.pacer.time()), 2 * kDt);
  EXPECT_LT(loop.wall - loop.pacer.time(), kPoseTimeout);
  // And it stays there.
  loop.runFor(2.0, kDt);
  EXPECT_LT(std::abs(loop.wall - loop.pacer.time()), 2 * kDt);
}

TEST(StepPacer, OwnClockStaysContinuousAndResumesItsRateAfterAStall)
{
  Loop loop(params(false, 2.0));
  loop.runFor(1.0, kDt);
  loop.tickAt(loop.wall + kStall);
  EXPECT_EQ(loop.skipped, 0.0);
  EXPECT_NEAR(loop.dropped, 2.0 * kStall - 0.1 - 20 * kDt, 2 * kDt);
  EXPECT_NEAR(loop.largest_step, kDt, 1e-9) << "the clock jumped";
  loop.runFor(0.05, kDt);  // the kept backlog is caught up
  const double after_catch_up = loop.pacer.time();
  const double wall_after_catch_up = loop.wall;
  loop.runFor(1.0, kDt);
  EXPECT_NEAR(loop.pacer.time() - after_catch_up, 2.0 * (loop.wall - wall_after_catch_up), 2 * kDt);
  EXPECT_NEAR(loop.largest_step, kDt, 1e-9);
}

TEST(StepPacer, AStallShorterThanTheBacklogIsCaughtUpCompletely)
{
  for (const bool follow : {true, false})
  {
    Loop loop(params(follow));
    loop.runFor(0.5, kDt);
    loop.tickAt(loop.wall + 0.08);  // a busy machine: 80 ms without a tick
    EXPECT_EQ(loop.skipped + loop.dropped, 0.0);
    loop.runFor(0.1, kDt);
    EXPECT_NEAR(loop.pacer.time(), loop.wall, kDt);
    EXPECT_NEAR(loop.largest_step, kDt, 1e-9);
  }
}

TEST(StepPacer, TicksRunAtMostTheBound)
{
  Loop loop(params(true));
  const PacerTick tick = loop.pacer.tick(10.0);
  EXPECT_EQ(tick.steps, 20);
}

TEST(StepPacer, ParametersAreChecked)
{
  StepPacerParams p = params(true);
  p.dt = 0.0;
  expectRejected(p, "dt");
  p = params(true);
  p.real_time_factor = -1.0;
  expectRejected(p, "real_time_factor");
  p = params(true);
  p.max_steps_per_tick = 0;
  expectRejected(p, "max_steps_per_tick");
  p = params(true);
  p.max_backlog = -0.1;
  expectRejected(p, "max_backlog");
}

TEST(Decimation, OutputsComeAtTheNearestRateTheStepsAllow)
{
  EXPECT_EQ(decimation(400.0, 200.0), 2);  // the simulator's wheel_states
  EXPECT_EQ(decimation(400.0, 50.0), 8);   // its ground truth
  EXPECT_EQ(decimation(400.0, 2.0), 200);  // its trail
  EXPECT_EQ(decimation(400.0, 15.0), 27);  // 26.67 steps: rounded, 14.8 Hz
  EXPECT_EQ(decimation(400.0, 400.0), 1);
  EXPECT_EQ(decimation(400.0, 1000.0), 1);  // faster than the steps: every step
}

}  // namespace
}  // namespace diff_drive_nav
