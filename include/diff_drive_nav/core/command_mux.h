/// \file
/// Arbitration between a person and the autonomy (SPEC §5, teleoperation), ROS-free: teleop
/// has priority while it is publishing; autonomy gets the robot back after a silence of
/// teleop. Times are plain seconds of whatever clock the caller uses.
#pragma once

#include <string>

#include "diff_drive_nav/core/command_watchdog.h"

namespace diff_drive_nav
{
/// The sources of velocity commands, and "nobody".
enum class CommandSource
{
  kNone,      ///< Neither source published lately
  kTeleop,    ///< A person (teleop/cmd_vel): the priority input
  kAutonomy,  ///< The controller (controller/cmd_vel)
};

/// "none", "teleop" or "autonomy": the names published on ~active_source.
std::string toString(CommandSource source);

/// Parameters of cmd_mux (config/cmd_mux.yaml holds the same defaults).
struct CommandMuxParams
{
  double teleop_timeout = 1.0;    ///< Teleop silence after which autonomy may drive [s], > 0
  double autonomy_timeout = 0.5;  ///< Autonomy silence after which no one drives [s], > 0
  double rate = 20.0;             ///< Rate of re-checking the source in charge [Hz], > 0

  /// Throws std::invalid_argument naming the first parameter that breaks its rule.
  void validate() const;
};

/// What the caller must do after a command arrived or the clock moved on.
struct MuxDecision
{
  bool forward = false;         ///< Forward the offered command to the output
  bool source_changed = false;  ///< The source in charge changed: publish the new one
  bool send_stop = false;       ///< Control lapsed with no one to take over: publish one zero
};

/// Priority/timeout arbitration of two command streams. A source is alive while its last
/// command is at most its timeout old; the source in charge is teleop when it is alive, else
/// autonomy when it is alive, else none. Commands of the source in charge are forwarded; the
/// others are dropped.
class CommandMux
{
public:
  /// \param params  Timeouts (validated)
  explicit CommandMux(const CommandMuxParams& params);

  /// A (finite) command of `source` arrived.
  /// \param source  kTeleop or kAutonomy
  /// \param now     Arrival time [s]
  MuxDecision offer(CommandSource source, double now);

  /// Re-evaluates the source in charge without a command, so that a silent source loses
  /// control on time. Call it periodically (CommandMuxParams::rate).
  /// \param now  Current time [s]
  MuxDecision tick(double now);

  /// The source in charge at the last offer() or tick().
  CommandSource activeSource() const { return active_; }

private:
  /// Updates active_ for time now; fills source_changed and send_stop.
  MuxDecision reevaluate(double now);

  CommandWatchdog teleop_;
  CommandWatchdog autonomy_;
  CommandSource active_ = CommandSource::kNone;
};

}  // namespace diff_drive_nav
