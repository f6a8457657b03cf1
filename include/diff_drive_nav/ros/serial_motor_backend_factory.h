/// \file
/// Builds the serial backend of the motor driver, wired to ROS time and logging.
#pragma once

#include <memory>

#include "diff_drive_nav/core/motor_backend.h"
#include "diff_drive_nav/core/motor_driver_params.h"

namespace diff_drive_nav
{
/// The serial backend for the driver's parameters (port, baud, ticks_per_revolution,
/// reconnect_period). It opens the port in the background and keeps retrying while it is gone.
/// max_wheel_speed [rad/s] (robot.yaml) bounds the encoder counts accepted as plausible.
std::unique_ptr<MotorBackend> makeSerialMotorBackend(const MotorDriverParams& params,
                                                     double max_wheel_speed);

}  // namespace diff_drive_nav
