/// \file
/// First-order DC motor model of a driven wheel: tau * w_dot = K * u - w, with the input
/// voltage saturated to the supply. The model is linear, so a step with u held constant is
/// integrated exactly (no step-size error at any physics rate).
#pragma once

namespace diff_drive_nav
{
/// Constants of the motor (and gearbox) as seen at the wheel. The defaults give a no-load speed
/// of 18 rad/s at 12 V, above the robot's 15 rad/s wheel-speed limit.
struct DcMotorParams
{
  double gain = 1.5;           ///< K: steady-state wheel speed per volt [rad/s per V], > 0
  double time_constant = 0.1;  ///< tau: mechanical time constant [s], > 0
  double max_voltage = 12.0;   ///< Supply voltage: |u| is clamped to it [V], > 0

  /// Throws std::invalid_argument naming the first parameter that breaks its rule.
  void validate() const;
};

/// Motor commands of the two driven wheels (SPEC §1: u1 right, u2 left).
struct WheelVoltages
{
  double right = 0.0;  ///< u1, right motor [V]
  double left = 0.0;   ///< u2, left motor [V]
};

/// Wheel speed and the angle turned over one step.
struct MotorStep
{
  double speed = 0.0;  ///< Wheel speed at the end of the step [rad/s]
  double angle = 0.0;  ///< Angle turned during the step [rad]
};

/// Exact solution over dt with u held constant: w(t) = w_inf + (w0 - w_inf) exp(-t / tau),
/// w_inf = K sat(u), and the angle is its integral.
/// \param params  Motor constants
/// \param speed   Wheel speed at the start of the step [rad/s]
/// \param voltage Commanded voltage [V]; clamped to +-max_voltage, NaN counts as 0
/// \param dt      Step length [s], >= 0
MotorStep stepMotor(const DcMotorParams& params, double speed, double voltage, double dt);

/// The voltage clamped to +-max_voltage; NaN becomes 0 (a broken command must not drive).
double saturateVoltage(const DcMotorParams& params, double voltage);

}  // namespace diff_drive_nav
