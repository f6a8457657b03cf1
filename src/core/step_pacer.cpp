#include "diff_drive_nav/core/step_pacer.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "diff_drive_nav/core/robot_params.h"
#include "diff_drive_nav/core/validation.h"

namespace diff_drive_nav
{
void StepPacerParams::validate() const
{
  requirePositive("dt", dt);
  requirePositive("real_time_factor", real_time_factor);
  requireAtLeast("max_steps_per_tick", max_steps_per_tick, 1);
  requireNonNegative("max_backlog", max_backlog);
}

StepPacer::StepPacer(const StepPacerParams& params, double wall_now)
    : params_(params), dt_(params.dt), anchor_wall_(wall_now)
{
  params_.validate();
}

int decimation(double step_rate, double rate)
{
  return std::max(1, static_cast<int>(std::lround(step_rate / rate)));
}

PacerTick StepPacer::tick(double wall_now)
{
  PacerTick result;
  const double elapsed = (wall_now - anchor_wall_) * params_.real_time_factor;
  std::int64_t due = static_cast<std::int64_t>(std::floor(elapsed / dt_)) - steps_;
  if (due <= 0)
    return result;
  const auto kept =
      static_cast<std::int64_t>(std::floor(params_.max_backlog / dt_)) + params_.max_steps_per_tick;
  if (due > kept)
  {
    const std::int64_t drop = due - kept;
    if (params_.follow_wall_clock)
    {
      steps_ += drop;  // the clock jumps: no physics over the stall
      result.skipped = static_cast<double>(drop) * dt_;
    }
    else
    {
      anchor_wall_ += static_cast<double>(drop) * dt_ / params_.real_time_factor;
      result.dropped = static_cast<double>(drop) * dt_;
    }
    due = kept;
  }
  result.steps = static_cast<int>(std::min<std::int64_t>(due, params_.max_steps_per_tick));
  return result;
}

double StepPacer::advance()
{
  ++steps_;
  return time();
}

}  // namespace diff_drive_nav
