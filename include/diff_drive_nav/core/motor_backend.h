/// \file
/// The motor driver's view of the hardware: send two motor voltages, receive encoder samples.
/// The simulator backend (topics) and the serial backend (a motor-controller board) implement it.
#pragma once

#include <string>
#include <vector>

#include "diff_drive_nav/core/dc_motor.h"
#include "diff_drive_nav/core/types.h"

namespace diff_drive_nav
{
/// One reading of both wheel encoders.
struct EncoderSample
{
  double stamp = 0.0;    ///< When it was taken, on the driver's clock [s]
  WheelAngles position;  ///< Absolute wheel angles (right, left) [rad], positive forward
  WheelSpeeds velocity;  ///< Wheel speeds (right, left) [rad/s]
  /// The counts restarted (the board was reset): the odometry must not difference this sample
  /// against the previous one.
  bool restarted = false;
};

/// What the motor driver needs from the hardware, and nothing more.
class MotorBackend
{
public:
  virtual ~MotorBackend() = default;

  /// Sends the motor commands (the hardware clamps them to its supply as well).
  virtual void command(const WheelVoltages& voltages) = 0;

  /// Appends the encoder samples that arrived since the last call, oldest first.
  virtual void takeSamples(std::vector<EncoderSample>& samples) = 0;

  /// One line about the link for the log (counts of frames, errors, connection state).
  virtual std::string status() const = 0;
};

}  // namespace diff_drive_nav
