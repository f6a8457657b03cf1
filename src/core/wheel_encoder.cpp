#include "diff_drive_nav/core/wheel_encoder.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "diff_drive_nav/core/robot_params.h"
#include "diff_drive_nav/core/validation.h"

namespace diff_drive_nav
{
namespace
{
constexpr double kTwoPi = 6.283185307179586476925286766559;
}

void EncoderParams::validate() const
{
  requireNonNegative("ticks_per_revolution", ticks_per_revolution);  // 0 = no quantisation
  requireNonNegative("encoder_noise", noise);
}

WheelEncoder::WheelEncoder(const EncoderParams& params) : params_(params)
{
  params_.validate();
}

void WheelEncoder::advance(double increment, std::mt19937& random)
{
  counted_ += increment;
  if (params_.noise > 0.0 && increment != 0.0)
    counted_ += params_.noise * std::sqrt(std::abs(increment)) * gaussian_(random);
}

std::int64_t WheelEncoder::ticks() const
{
  if (params_.ticks_per_revolution == 0)
    return 0;
  return static_cast<std::int64_t>(std::floor(counted_ * params_.ticks_per_revolution / kTwoPi));
}

double WheelEncoder::position() const
{
  if (params_.ticks_per_revolution == 0)
    return counted_;
  return static_cast<double>(ticks()) * kTwoPi / params_.ticks_per_revolution;
}

}  // namespace diff_drive_nav
