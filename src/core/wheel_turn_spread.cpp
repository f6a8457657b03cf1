#include "diff_drive_nav/core/wheel_turn_spread.h"

#include <algorithm>
#include <cmath>

#include "diff_drive_nav/core/validation.h"

namespace diff_drive_nav
{
WheelTurnSpread::WheelTurnSpread(double dt) : dt_(dt)
{
  requirePositive("dt", dt);
}

void WheelTurnSpread::report(const WheelAngles& angles, double time)
{
  if (received_)
  {
    pending_.right += angles.right - angles_.right;
    pending_.left += angles.left - angles_.left;
    const double period = std::clamp(time - time_, dt_, kMaxSpreadPeriod);
    steps_left_ = static_cast<int>(std::lround(period / dt_));
  }
  angles_ = angles;
  time_ = time;
  received_ = true;
}

WheelSpeeds WheelTurnSpread::next(double step)
{
  if (steps_left_ <= 0)
    return WheelSpeeds();
  const double share = 1.0 / steps_left_--;
  const WheelSpeeds speeds{pending_.right * share / step, pending_.left * share / step};
  pending_.right *= 1.0 - share;
  pending_.left *= 1.0 - share;
  return speeds;
}

}  // namespace diff_drive_nav
