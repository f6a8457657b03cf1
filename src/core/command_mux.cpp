#include "diff_drive_nav/core/command_mux.h"

#include <stdexcept>

#include "diff_drive_nav/core/robot_params.h"

namespace diff_drive_nav
{
std::string toString(CommandSource source)
{
  switch (source)
  {
    case CommandSource::kTeleop:
      return "teleop";
    case CommandSource::kAutonomy:
      return "autonomy";
    case CommandSource::kNone:
      break;
  }
  return "none";
}

void CommandMuxParams::validate() const
{
  requirePositive("teleop_timeout", teleop_timeout);
  requirePositive("autonomy_timeout", autonomy_timeout);
  requirePositive("rate", rate);
}

CommandMux::CommandMux(const CommandMuxParams& params)
    : teleop_(params.teleop_timeout), autonomy_(params.autonomy_timeout)
{
  params.validate();
}

MuxDecision CommandMux::offer(CommandSource source, double now)
{
  if (source == CommandSource::kTeleop)
    teleop_.feed(now);
  else if (source == CommandSource::kAutonomy)
    autonomy_.feed(now);
  else
    throw std::invalid_argument("CommandMux::offer: a command must come from teleop or autonomy");
  MuxDecision decision = reevaluate(now);
  decision.forward = active_ == source;
  return decision;
}

MuxDecision CommandMux::tick(double now)
{
  return reevaluate(now);
}

MuxDecision CommandMux::reevaluate(double now)
{
  CommandSource next = CommandSource::kNone;
  if (!teleop_.expired(now))
    next = CommandSource::kTeleop;
  else if (!autonomy_.expired(now))
    next = CommandSource::kAutonomy;

  MuxDecision decision;
  decision.source_changed = next != active_;
  // The last forwarded command may be non-zero (a teleop node that died without its zero);
  // when nobody takes over, stop the robot here instead of relying on the driver's timeout.
  decision.send_stop = decision.source_changed && next == CommandSource::kNone;
  active_ = next;
  return decision;
}

}  // namespace diff_drive_nav
