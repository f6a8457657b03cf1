/// \file
/// Lockstep of a simulator that publishes its own /clock with the nodes it feeds:
/// the simulated clock advances only as far as the command chain keeps up, so a
/// real_time_factor the machine cannot sustain runs slower with the same outcome instead of the
/// simulator running ahead of its driver (which would see stale commands, late poses and
/// timeouts that a real robot never sees).
///
/// The gate follows the stamps of the commands the simulator receives (the motor driver's
/// wheel_cmd, stamped with the simulated time it was computed at): the clock may reach at most
/// the last command's stamp plus max_lead, a little more than the driver's period so that an
/// on-time driver never holds it. Before the first command the gate is open (nothing to wait
/// for yet). When it has held the clock for wall_timeout of wall time without a new command
/// (a dead or stopped driver), it opens until the next command arrives: the clock runs on, and
/// the simulator's own command timeout (in simulated time) stops the motors as before.
///
/// More followers may be added (addFollower): the controller, whose commands the driver turns
/// into wheel_cmd, answers on its own period. The clock waits for each engaged follower in the
/// same way, each with its own lead (its period: with the lead equal to the period the clock
/// stops exactly at each of the follower's ticks until the follower has answered it, so every
/// tick sees the same simulated state whatever the wall clock does; the followers' ticks fall
/// on fixed grids of simulated time, nextGridTick(), so that their order is the same too).
/// ROS-free, with the clocks injected, so that it is unit-tested without a roscore.
#pragma once

#include <cstdint>
#include <vector>

namespace diff_drive_nav
{
struct LockstepGateParams
{
  /// How far the simulated clock may run ahead of the last command's stamp [s], > 0. More than
  /// the command period, or an on-time command chain would hold the clock at every period.
  double max_lead = 0.03;
  /// Wall time the gate holds the clock before it gives up waiting for a command [s], > 0.
  double wall_timeout = 0.25;

  /// Throws std::invalid_argument naming the first field that breaks its rule.
  void validate() const;
};

class LockstepGate
{
public:
  /// \throws std::invalid_argument when params.validate() does
  explicit LockstepGate(const LockstepGateParams& params);

  /// Adds a follower the clock also waits for, at most max_lead [s] (> 0) ahead of its last
  /// answer; open until its first answer. Returns its index for onAnswer().
  /// \throws std::invalid_argument naming max_lead when it is not positive
  int addFollower(double max_lead);

  /// A command stamped command_time [s, simulated] arrived: onAnswer(0, command_time).
  void onCommand(double command_time) { onAnswer(0, command_time); }

  /// Follower `follower` answered at answer_time [s, simulated]. A stamp older than its newest
  /// one is ignored (out of order); a newer one re-engages it (after a timeout).
  /// An unknown index is ignored.
  void onAnswer(int follower, double answer_time);

  /// Whether the clock may advance to next_time [s, simulated] at wall time wall_now [s] (any
  /// origin, always the same one). While it says no, the wall time of the first refusal is
  /// kept; a refusal wall_timeout after it opens the gate instead (see the file comment).
  bool allows(double next_time, double wall_now);

  /// True while the gate is open for want of commands (none yet, or none for wall_timeout).
  bool waitingForCommands() const { return !followers_.front().engaged; }
  /// Whether the clock currently waits for follower `follower` (false for an unknown index).
  bool waitsFor(int follower) const;
  /// Wall-clock fallbacks so far (the gate held for wall_timeout and opened).
  int timeouts() const { return timeouts_; }
  const LockstepGateParams& params() const { return params_; }

private:
  struct Follower
  {
    double max_lead = 0.0;  ///< [s]
    bool has_answer = false;
    bool engaged = false;  ///< Answered, and not timed out since
    double last = 0.0;     ///< Newest answer's stamp [s, simulated]
  };
  /// Whether follower f lets the clock reach next_time.
  static bool lets(const Follower& f, double next_time);

  LockstepGateParams params_;
  std::vector<Follower> followers_;  ///< [0]: the command chain (params_.max_lead)
  bool holding_ = false;             ///< The last call to allows() refused
  double hold_since_ = 0.0;          ///< Wall time of the first refusal of the current hold [s]
  int timeouts_ = 0;
};

/// The first tick strictly after now_ns on the grid k * period_ns + offset_ns (k integer) [ns].
/// Nodes on one simulated clock tick on such grids (ros/grid_timer.h) so that their ticks fall
/// at the same simulated times, in the same order, in every run: a timer's phase would
/// otherwise be the clock's value when the node happened to create it.
/// \throws std::invalid_argument when period_ns is not positive or offset_ns not in
/// [0, period_ns)
std::int64_t nextGridTick(std::int64_t now_ns, std::int64_t period_ns, std::int64_t offset_ns);

}  // namespace diff_drive_nav
