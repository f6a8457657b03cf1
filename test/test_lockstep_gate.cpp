#include <gtest/gtest.h>

#include "expect_rejected.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <utility>

#include "diff_drive_nav/core/lockstep_gate.h"
#include "diff_drive_nav/core/step_pacer.h"

namespace diff_drive_nav
{
namespace
{
constexpr double kDt = 0.0025;             // the simulator's 400 Hz
constexpr double kDriverPeriod = 0.01;     // config/motor_driver.yaml: 100 Hz
constexpr double kWheelCmdTimeout = 0.25;  // config/simulator.yaml

LockstepGateParams gateParams()
{
  LockstepGateParams p;
  p.max_lead = 0.03;
  p.wall_timeout = 0.25;
  return p;
}

TEST(LockstepGate, RejectsNonPositiveParameters)
{
  LockstepGateParams p = gateParams();
  p.max_lead = 0.0;
  expectRejected(p, "max_lead");
  p = gateParams();
  p.wall_timeout = -1.0;
  expectRejected(p, "wall_timeout");
  p.wall_timeout = std::nan("");
  expectInvalidArgumentNaming([&] { LockstepGate gate(p); }, "wall_timeout");
}

TEST(LockstepGate, IsOpenBeforeTheFirstCommand)
{
  LockstepGate gate(gateParams());
  EXPECT_TRUE(gate.waitingForCommands());
  EXPECT_TRUE(gate.allows(100.0, 0.0));
}

TEST(LockstepGate, HoldsTheClockAtTheLastCommandPlusTheLead)
{
  LockstepGate gate(gateParams());
  gate.onCommand(1.0);
  EXPECT_FALSE(gate.waitingForCommands());
  EXPECT_TRUE(gate.allows(1.03, 0.0));
  EXPECT_FALSE(gate.allows(1.0325, 0.0));
  EXPECT_FALSE(gate.allows(1.0325, 0.2));  // within wall_timeout: still held
  gate.onCommand(1.01);                    // the driver caught up by one period
  EXPECT_TRUE(gate.allows(1.0325, 0.21));
  EXPECT_TRUE(gate.allows(1.04, 0.21));
  EXPECT_FALSE(gate.allows(1.0425, 0.21));
  EXPECT_EQ(gate.timeouts(), 0);
}

TEST(LockstepGate, IgnoresStampsOlderThanTheNewest)
{
  LockstepGate gate(gateParams());
  gate.onCommand(2.0);
  gate.onCommand(1.0);  // out of order
  gate.onCommand(std::nan(""));
  EXPECT_TRUE(gate.allows(2.03, 0.0));
  EXPECT_FALSE(gate.allows(2.0325, 0.0));
}

TEST(LockstepGate, OpensAfterTheWallTimeoutAndReengagesOnTheNextCommand)
{
  LockstepGate gate(gateParams());
  gate.onCommand(1.0);
  EXPECT_FALSE(gate.allows(1.05, 10.0));
  EXPECT_FALSE(gate.allows(1.05, 10.249));
  EXPECT_TRUE(gate.allows(1.05, 10.25));  // a dead driver: the clock runs on
  EXPECT_TRUE(gate.waitingForCommands());
  EXPECT_EQ(gate.timeouts(), 1);
  EXPECT_TRUE(gate.allows(5.0, 10.3));
  gate.onCommand(1.0);  // the dead driver's old stamp again: still open
  EXPECT_TRUE(gate.allows(5.0, 10.3));
  gate.onCommand(5.0);  // it is back
  EXPECT_FALSE(gate.waitingForCommands());
  EXPECT_FALSE(gate.allows(5.05, 10.4));
  // A new hold gets a full wall_timeout of its own.
  EXPECT_FALSE(gate.allows(5.05, 10.6));
  EXPECT_TRUE(gate.allows(5.05, 10.65));
  EXPECT_EQ(gate.timeouts(), 2);
}

/// The simulator's loop (StepPacer at a real_time_factor the machine cannot sustain, the gate
/// before each step) with a motor driver on its clock: a command every driver period of
/// simulated time, stamped with the simulated time it was computed at, reaching the simulator
/// `latency` of wall time later (the commands in flight pipeline, as on a topic).
struct LockstepLoop
{
  StepPacer pacer;
  LockstepGate gate;
  double wall = 0.0;
  double latency;  ///< Wall time from a command's computation to its arrival [s]
  bool driver_alive = true;
  double next_command_due = 0.0;  ///< Simulated time of the driver's next period [s]
  std::deque<std::pair<double, double>> in_flight;  ///< (stamp, wall arrival) [s]
  double newest_command = -1.0;                     ///< Newest stamp the simulator received [s]
  double largest_lead = 0.0;  ///< Largest clock - newest_command after a step [s]

  LockstepLoop(double real_time_factor, double latency_wall)
      : pacer(pacerParams(real_time_factor), 0.0), gate(gateParams()), latency(latency_wall)
  {
  }
  static StepPacerParams pacerParams(double real_time_factor)
  {
    StepPacerParams p;
    p.dt = kDt;
    p.real_time_factor = real_time_factor;
    p.max_steps_per_tick = 20;
    p.max_backlog = 0.0;  // own /clock, as the node does it
    p.follow_wall_clock = false;
    return p;
  }
  void tickAt(double wall_now)
  {
    wall = wall_now;
    while (!in_flight.empty() && in_flight.front().second <= wall)
    {
      gate.onCommand(in_flight.front().first);
      newest_command = in_flight.front().first;
      in_flight.pop_front();
    }
    if (driver_alive && pacer.time() >= next_command_due)
    {
      in_flight.emplace_back(pacer.time(), wall + latency);
      next_command_due = pacer.time() + kDriverPeriod;  // a late timer fires once
    }
    const PacerTick tick = pacer.tick(wall);
    for (int i = 0; i < tick.steps; ++i)
    {
      if (!gate.allows(pacer.time() + kDt, wall))
        break;
      pacer.advance();
      if (newest_command >= 0.0)
        largest_lead = std::max(largest_lead, pacer.time() - newest_command);
    }
  }
  void runFor(double duration, double period)
  {
    const double end = wall + duration;
    while (wall + period <= end + 1e-12)
      tickAt(wall + period);
  }
};

TEST(LockstepGate, ASlowDriverSlowsTheClockInsteadOfFallingBehind)
{
  // Factor 10 asked for, a driver whose command reaches the simulator 10 ms of wall time after
  // it read the clock: the clock may run max_lead ahead of each, 3x at most.
  LockstepLoop loop(10.0, 0.01);
  loop.runFor(20.0, kDt / 10.0);
  EXPECT_EQ(loop.gate.timeouts(), 0);
  EXPECT_LE(loop.largest_lead, gateParams().max_lead + 1e-9);
  // The driver never sees its commands time out in the simulator.
  EXPECT_LT(loop.largest_lead, kWheelCmdTimeout);
  const double factor = loop.pacer.time() / loop.wall;
  EXPECT_GT(factor, 2.5);   // it runs, as fast as the driver allows
  EXPECT_LT(factor, 3.05);  // but no faster than the driver keeps up
}

TEST(LockstepGate, AFastDriverDoesNotSlowTheClock)
{
  LockstepLoop loop(5.0, 0.0005);  // 0.5 ms per 10 ms command: 20x possible
  loop.runFor(10.0, kDt / 5.0);
  EXPECT_EQ(loop.gate.timeouts(), 0);
  EXPECT_NEAR(loop.pacer.time() / loop.wall, 5.0, 0.05);
}

TEST(LockstepGate, ADeadDriverLeavesTheClockRunningAfterTheWallTimeout)
{
  LockstepLoop loop(1.0, 0.001);
  loop.runFor(2.0, kDt);
  loop.driver_alive = false;  // the driver dies: no command any more
  const double died = loop.pacer.time();
  loop.runFor(3.0, kDt);
  EXPECT_EQ(loop.gate.timeouts(), 1);
  // Held for wall_timeout, then on at the factor: the simulator's wheel_cmd_timeout (simulated
  // time) is reached and stops the motors.
  EXPECT_GT(loop.pacer.time() - died, kWheelCmdTimeout + 1.0);
  EXPECT_LT(loop.pacer.time() - died, 3.0 - gateParams().wall_timeout + 0.05);
}

TEST(LockstepGate, AFollowerHoldsTheClockOnItsOwnLead)
{
  LockstepGateParams p = gateParams();
  p.max_lead = 0.01;  // the driver's period
  LockstepGate gate(p);
  const int controller = gate.addFollower(0.02);  // the controller's period
  EXPECT_FALSE(gate.waitsFor(controller));        // open until its first answer
  gate.onCommand(1.0);
  gate.onAnswer(controller, 1.0);
  EXPECT_TRUE(gate.waitsFor(controller));
  EXPECT_TRUE(gate.allows(1.01, 0.0));  // exactly at the driver's next tick
  EXPECT_FALSE(gate.allows(1.0125, 0.0));
  gate.onCommand(1.01);
  EXPECT_TRUE(gate.allows(1.02, 0.0));
  gate.onCommand(1.02);
  EXPECT_FALSE(gate.allows(1.0225, 0.0));  // the controller has not answered its tick at 1.02
  gate.onAnswer(controller, 0.99);         // older than its newest: ignored
  gate.onAnswer(controller, std::nan(""));
  EXPECT_FALSE(gate.allows(1.0225, 0.0));
  gate.onAnswer(controller, 1.02);
  EXPECT_TRUE(gate.allows(1.0225, 0.0));
  EXPECT_EQ(gate.timeouts(), 0);
  EXPECT_FALSE(gate.waitsFor(7));
  gate.onAnswer(7, 100.0);  // unknown: ignored
  gate.onAnswer(-1, 100.0);
  EXPECT_FALSE(gate.allows(1.0325, 0.0));
}

TEST(LockstepGate, TheWallTimeoutOpensOnlyTheFollowersThatHold)
{
  LockstepGate gate(gateParams());
  const int controller = gate.addFollower(0.02);
  gate.onCommand(1.0);
  gate.onAnswer(controller, 1.0);
  gate.onCommand(1.01);
  EXPECT_FALSE(gate.allows(1.025, 10.0));  // the controller holds, the driver does not
  EXPECT_TRUE(gate.allows(1.025, 10.25));  // the controller is dead: it is not waited for
  EXPECT_FALSE(gate.waitsFor(controller));
  EXPECT_FALSE(gate.waitingForCommands());  // the driver still is
  EXPECT_EQ(gate.timeouts(), 1);
  EXPECT_TRUE(gate.timedOutLast(controller));
  EXPECT_FALSE(gate.timedOutLast(0));
  EXPECT_FALSE(gate.allows(1.0425, 10.3));
}

TEST(LockstepGate, RejectsAFollowerWithoutAPositiveLead)
{
  LockstepGate gate(gateParams());
  expectInvalidArgumentNaming([&] { gate.addFollower(0.0); }, "max_lead");
  expectInvalidArgumentNaming([&] { gate.addFollower(std::nan("")); }, "max_lead");
}

/// The simulator with a driver (100 Hz) and a controller (50 Hz, its ticks 5 ms after the
/// driver's) on its clock. A tick's callback runs a random wall latency after the clock reached
/// the tick and reads the clock then; its answer reaches the simulator another latency later.
/// Returns how many ticks after the start-up read a clock past their own time
/// (those see a state that depends on the wall clock), over `duration` of simulated time at
/// `factor`.
int ticksComputedLate(double factor, double driver_lead, double controller_lead, double duration)
{
  LockstepGateParams p = gateParams();
  p.max_lead = driver_lead;
  LockstepGate gate(p);
  constexpr double kControllerPeriod = 0.02;
  constexpr double kControllerPhase = 0.005;
  const int controller = gate.addFollower(controller_lead);
  StepPacer pacer(LockstepLoop::pacerParams(factor), 0.0);
  struct Event
  {
    int follower;
    double tick;  ///< Its simulated time [s]
    double wall;  ///< When it happens [s]
  };
  std::deque<Event> callbacks, answers;
  double next_tick[2] = {kDriverPeriod, kControllerPhase};
  const double periods[2] = {kDriverPeriod, kControllerPeriod};
  int late = 0, ticks = 0;
  unsigned state = 12345u;
  const auto latency = [&state]
  {
    state = state * 1664525u + 1013904223u;  // 0.05 .. 1.5 ms of wall time
    return 0.00005 + 0.00145 * static_cast<double>(state >> 8) / static_cast<double>(1u << 24);
  };
  const auto byWall = [](const Event& a, const Event& b) { return a.wall < b.wall; };
  double wall = 0.0;
  while (pacer.time() < duration && wall < 100.0 * duration)
  {
    wall += kDt / factor;
    while (!answers.empty() && answers.front().wall <= wall)
    {
      gate.onAnswer(answers.front().follower, answers.front().tick);
      answers.pop_front();
    }
    while (!callbacks.empty() && callbacks.front().wall <= wall)
    {
      const Event& callback = callbacks.front();
      // (Until a follower's first answer the gate does not wait for it: the first 0.1 s are the
      // start-up, when the clock may have passed the next tick already.)
      late += callback.tick > 0.1 && pacer.time() > callback.tick + 1e-9;
      ++ticks;
      answers.push_back({callback.follower, callback.tick, wall + latency()});
      std::stable_sort(answers.begin(), answers.end(), byWall);
      callbacks.pop_front();
    }
    for (int f = 0; f < 2; ++f)
      if (pacer.time() >= next_tick[f] - 1e-9)
      {
        callbacks.push_back({f == 0 ? 0 : controller, next_tick[f], wall + latency()});
        std::stable_sort(callbacks.begin(), callbacks.end(), byWall);
        next_tick[f] += periods[f];
      }
    const PacerTick tick = pacer.tick(wall);
    for (int i = 0; i < tick.steps; ++i)
    {
      if (!gate.allows(pacer.time() + kDt, wall))
        break;
      pacer.advance();
    }
  }
  EXPECT_GE(pacer.time(), duration) << "factor " << factor;
  EXPECT_EQ(gate.timeouts(), 0) << "factor " << factor;
  EXPECT_NEAR(ticks, duration * 150.0, 3.0) << "factor " << factor;  // 100 + 50 Hz
  return late;
}

TEST(LockstepGate, WithLeadsEqualToThePeriodsEveryTickIsComputedAtItsOwnTime)
{
  for (const double factor : {1.0, 5.0, 10.0})
  {
    EXPECT_EQ(ticksComputedLate(factor, kDriverPeriod, 0.02, 5.0), 0) << "factor " << factor;
    // The former lead of 0.03 on the driver alone: the clock runs on while ticks are computed.
    EXPECT_GT(ticksComputedLate(factor, 0.03, 1e9, 5.0), 100) << "factor " << factor;
  }
}

TEST(NextGridTick, IsTheFirstGridTimeStrictlyAfterNow)
{
  constexpr std::int64_t kMs = 1000000;
  EXPECT_EQ(nextGridTick(0, 10 * kMs, 0), 10 * kMs);
  EXPECT_EQ(nextGridTick(0, 20 * kMs, 5 * kMs), 5 * kMs);
  EXPECT_EQ(nextGridTick(5 * kMs, 20 * kMs, 5 * kMs), 25 * kMs);  // on a tick: the next one
  EXPECT_EQ(nextGridTick(5 * kMs - 1, 20 * kMs, 5 * kMs), 5 * kMs);
  EXPECT_EQ(nextGridTick(1234567 * kMs + 1, 10 * kMs, 0), 1234570 * kMs);
  EXPECT_EQ(nextGridTick(-3 * kMs, 10 * kMs, 5 * kMs), 5 * kMs);
  EXPECT_EQ(nextGridTick(-7 * kMs, 10 * kMs, 5 * kMs), -5 * kMs);
  // A wall clock's nanoseconds since 1970.
  const std::int64_t wall = 1765800000123456789;
  EXPECT_EQ(nextGridTick(wall, 20 * kMs, 5 * kMs), 1765800000125000000);
}

TEST(NextGridTick, RejectsABadPeriodOrOffsetByName)
{
  expectInvalidArgumentNaming([] { nextGridTick(0, 0, 0); }, "period");
  expectInvalidArgumentNaming([] { nextGridTick(0, 10, -1); }, "offset");
  expectInvalidArgumentNaming([] { nextGridTick(0, 10, 10); }, "offset");
}

}  // namespace
}  // namespace diff_drive_nav
