#include "diff_drive_nav/ros/serial_motor_backend_factory.h"

#include <stdexcept>

namespace diff_drive_nav
{
std::unique_ptr<MotorBackend> makeSerialMotorBackend(const MotorDriverParams&)
{
  throw std::invalid_argument("backend = serial: not built yet");
}

}  // namespace diff_drive_nav
