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
/// ROS-free, with the clocks injected, so that it is unit-tested without a roscore.
#pragma once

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

  /// A command stamped command_time [s, simulated] arrived. A stamp older than the newest one
  /// seen is ignored (out of order); a newer one re-engages an open gate.
  void onCommand(double command_time);

  /// Whether the clock may advance to next_time [s, simulated] at wall time wall_now [s] (any
  /// origin, always the same one). While it says no, the wall time of the first refusal is
  /// kept; a refusal wall_timeout after it opens the gate instead (see the file comment).
  bool allows(double next_time, double wall_now);

  /// True while the gate is open for want of commands (none yet, or none for wall_timeout).
  bool waitingForCommands() const { return !engaged_; }
  /// Wall-clock fallbacks so far (the gate held for wall_timeout and opened).
  int timeouts() const { return timeouts_; }
  const LockstepGateParams& params() const { return params_; }

private:
  LockstepGateParams params_;
  bool has_command_ = false;
  bool engaged_ = false;       ///< A command arrived and the fallback has not opened the gate since
  double last_command_ = 0.0;  ///< Newest command stamp [s, simulated]
  bool holding_ = false;       ///< The last call to allows() refused
  double hold_since_ = 0.0;    ///< Wall time of the first refusal of the current hold [s]
  int timeouts_ = 0;
};

}  // namespace diff_drive_nav
