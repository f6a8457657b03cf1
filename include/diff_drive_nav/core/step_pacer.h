/// \file
/// Pacing of a fixed-step simulation against the wall clock (the simulator node's physics
/// loop), ROS-free so that a stall can be tested with an injected clock.
///
/// The steps due at a wall time are counted from an anchor, so late ticks are caught up and the
/// simulated clock does not drift from real_time_factor x wall time. After a stall (the process
/// stopped, a huge map loaded) the backlog is caught up at most max_steps_per_tick steps per
/// tick and at most max_backlog of it; the rest is dropped, in one of two ways:
/// - follow_wall_clock (no /clock: every stamp is compared with the wall clock by the other
///   nodes): the simulated time skips forward over the dropped steps, so stamps are fresh
///   again at once (the world stood still during the stall, as it did for everyone);
/// - otherwise (the simulator publishes /clock, its own time base): the anchor moves, the clock
///   stays continuous and simply ran slower for a while.
#pragma once

#include <cstdint>

namespace diff_drive_nav
{
struct StepPacerParams
{
  double dt = 0.0025;             ///< Simulated time per step [s], > 0
  double real_time_factor = 1.0;  ///< Simulated seconds per wall second, > 0
  int max_steps_per_tick = 20;    ///< Catch-up bound: steps run in one tick, >= 1
  double max_backlog = 0.1;       ///< Simulated time caught up after a stall [s], >= 0
  bool follow_wall_clock = true;  ///< Simulated time = wall time (no /clock of its own)

  /// Throws std::invalid_argument naming the first field that breaks its rule.
  void validate() const;
};

/// Every how many steps an output is made so that it comes at about `rate` [Hz] from steps at
/// `step_rate` [Hz]: round(step_rate / rate), at least 1 (every step).
int decimation(double step_rate, double rate);

/// What one tick asks for.
struct PacerTick
{
  int steps = 0;         ///< Steps to run now (call StepPacer::advance() before each)
  double skipped = 0.0;  ///< follow_wall_clock: simulated time jumped over [s]
  double dropped = 0.0;  ///< Otherwise: backlog given up, the clock ran slow by it [s]
};

class StepPacer
{
public:
  /// \param wall_now  Wall clock at step 0 [s] (any origin, the same as tick()'s)
  StepPacer(const StepPacerParams& params, double wall_now);

  /// The steps due at this wall time, within the catch-up bounds.
  PacerTick tick(double wall_now);
  /// Advances the simulated clock by one step; returns the new simulated time [s].
  double advance();
  /// Simulated time of the current state since step 0 [s].
  double time() const { return static_cast<double>(steps_) * dt_; }
  const StepPacerParams& params() const { return params_; }

private:
  StepPacerParams params_;
  double dt_;
  double anchor_wall_;      ///< Wall time at which step 0 was due [s]
  std::int64_t steps_ = 0;  ///< Steps since step 0, skipped ones included
};

}  // namespace diff_drive_nav
