#include "diff_drive_nav/ros/serial_motor_backend_factory.h"

#include <ros/ros.h>

#include <stdexcept>
#include <string>

#include "diff_drive_nav/io/serial_motor_backend.h"
#include "diff_drive_nav/ros/logging.h"

namespace diff_drive_nav
{
namespace
{
constexpr char kLogName[] = "motor_driver";
}  // namespace

std::unique_ptr<MotorBackend> makeSerialMotorBackend(const MotorDriverParams& params,
                                                     double max_wheel_speed)
{
  if (!isStandardBaudRate(params.baud))
    throw std::invalid_argument("baud = " + std::to_string(params.baud) +
                                ": not a standard line speed (9600 ... 4000000)");
  SerialBackendParams serial;
  serial.port = params.port;
  serial.baud = params.baud;
  serial.ticks_per_revolution = params.ticks_per_revolution;
  serial.reconnect_period = params.reconnect_period;
  serial.max_wheel_speed = max_wheel_speed;
  return std::make_unique<SerialMotorBackend>(
      serial, [] { return ros::Time::now().toSec(); },
      [](LogLevel level, const std::string& text)
      {
        switch (level)
        {
          case LogLevel::kInfo:
            ROS_INFO_NAMED(kLogName, "%s: %s", nodeName(), text.c_str());
            break;
          case LogLevel::kWarn:
            ROS_WARN_NAMED(kLogName, "%s: %s", nodeName(), text.c_str());
            break;
          case LogLevel::kError:
            ROS_ERROR_NAMED(kLogName, "%s: %s", nodeName(), text.c_str());
            break;
        }
      });
}

}  // namespace diff_drive_nav
