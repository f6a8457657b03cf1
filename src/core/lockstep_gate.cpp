#include "diff_drive_nav/core/lockstep_gate.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "diff_drive_nav/core/validation.h"

namespace diff_drive_nav
{
namespace
{
/// Stamps travel as integer nanoseconds (ros::Time) and the clock as a sum of steps: a tick at
/// exactly the last answer plus the lead must pass despite the rounding of either [s].
constexpr double kStampTolerance = 1e-6;
}  // namespace

void LockstepGateParams::validate() const
{
  requirePositive("max_lead", max_lead);
  requirePositive("wall_timeout", wall_timeout);
}

LockstepGate::LockstepGate(const LockstepGateParams& params) : params_(params)
{
  params_.validate();
  Follower chain;
  chain.max_lead = params_.max_lead;
  followers_.push_back(chain);
}

int LockstepGate::addFollower(double max_lead)
{
  requirePositive("max_lead", max_lead);
  Follower follower;
  follower.max_lead = max_lead;
  followers_.push_back(follower);
  return static_cast<int>(followers_.size()) - 1;
}

void LockstepGate::onAnswer(int follower, double answer_time)
{
  if (follower < 0 || follower >= static_cast<int>(followers_.size()) ||
      !std::isfinite(answer_time))
    return;
  Follower& f = followers_[static_cast<std::size_t>(follower)];
  if (f.has_answer && answer_time <= f.last)
    return;  // out of order, or the same stamp again: nothing new has caught up
  f.has_answer = true;
  f.last = answer_time;
  f.engaged = true;
  holding_ = false;
}

bool LockstepGate::waitsFor(int follower) const
{
  return follower >= 0 && follower < static_cast<int>(followers_.size()) &&
         followers_[static_cast<std::size_t>(follower)].engaged;
}

bool LockstepGate::lets(const Follower& f, double next_time)
{
  return !f.engaged || next_time <= f.last + f.max_lead + kStampTolerance;
}

bool LockstepGate::allows(double next_time, double wall_now)
{
  bool all = true;
  for (const Follower& f : followers_)
    all = all && lets(f, next_time);
  if (all)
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
  // Nobody answers: run on without the followers that hold (their timeouts take over).
  for (Follower& f : followers_)
    if (!lets(f, next_time))
      f.engaged = false;
  holding_ = false;
  ++timeouts_;
  return true;
}

std::int64_t nextGridTick(std::int64_t now_ns, std::int64_t period_ns, std::int64_t offset_ns)
{
  if (period_ns <= 0)
    throw std::invalid_argument("period = " + std::to_string(period_ns) + " ns: must be > 0");
  if (offset_ns < 0 || offset_ns >= period_ns)
    throw std::invalid_argument("offset = " + std::to_string(offset_ns) +
                                " ns: must be in [0, period = " + std::to_string(period_ns) +
                                " ns)");
  const std::int64_t since = now_ns - offset_ns;
  // Floor division (now may be before the offset, e.g. at simulated time 0).
  std::int64_t k = since / period_ns;
  if (since % period_ns != 0 && since < 0)
    --k;
  return (k + 1) * period_ns + offset_ns;
}

}  // namespace diff_drive_nav
