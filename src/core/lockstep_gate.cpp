#include "diff_drive_nav/core/lockstep_gate.h"

#include <cmath>
#include <stdexcept>

#include "diff_drive_nav/core/robot_params.h"

namespace diff_drive_nav
{
void LockstepGateParams::validate() const
{
  requirePositive("max_lead", max_lead);
  requirePositive("wall_timeout", wall_timeout);
}

LockstepGate::LockstepGate(const LockstepGateParams& params) : params_(params)
{
  params_.validate();
}

void LockstepGate::onCommand(double command_time)
{
  if (!std::isfinite(command_time))
    return;
  if (has_command_ && command_time <= last_command_)
    return;  // out of order, or the same stamp again: nothing new has caught up
  has_command_ = true;
  last_command_ = command_time;
  engaged_ = true;
  holding_ = false;
}

bool LockstepGate::allows(double next_time, double wall_now)
{
  if (!engaged_ || next_time <= last_command_ + params_.max_lead)
  {
    holding_ = false;
    return true;
  }
  if (!holding_)
  {
    holding_ = true;
    hold_since_ = wall_now;
    return false;
  }
  if (wall_now - hold_since_ < params_.wall_timeout)
    return false;
  // Nobody answers: run on without the command chain (its timeouts take over).
  engaged_ = false;
  holding_ = false;
  ++timeouts_;
  return true;
}

}  // namespace diff_drive_nav
