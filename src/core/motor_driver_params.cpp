#include "diff_drive_nav/core/motor_driver_params.h"

#include "diff_drive_nav/core/validation.h"

namespace diff_drive_nav
{
std::string toString(MotorDriverBackend backend)
{
  static const char* const kNames[] = {"sim", "serial"};  // in declaration order
  return kNames[static_cast<int>(backend)];
}

MotorDriverBackend parseMotorDriverBackend(const std::string& name)
{
  return parseChoice("backend", name, {MotorDriverBackend::kSim, MotorDriverBackend::kSerial});
}

void MotorDriverParams::validate() const
{
  requirePositive("rate", rate);
  requirePositive("cmd_timeout", cmd_timeout);
  requirePositive("encoder_timeout", encoder_timeout);
  pi.validate();
  acceleration.validate();
  requireNonEmpty("odom_frame", odom_frame, "a frame");
  requireNonEmpty("base_frame", base_frame, "a frame");
  requireNonEmpty("right_joint", right_joint, "a joint");
  requireNonEmpty("left_joint", left_joint, "a joint");
  for (std::size_t i = 0; i < 6; ++i)
  {
    requireNonNegative("pose_covariance_diagonal", pose_covariance[i]);
    requireNonNegative("twist_covariance_diagonal", twist_covariance[i]);
  }
  if (serial())
    requireNonEmpty("port", port, "a serial device");
  requirePositive("baud", baud);
  requirePositive("ticks_per_revolution", ticks_per_revolution);
  requirePositive("reconnect_period", reconnect_period);
}

}  // namespace diff_drive_nav
