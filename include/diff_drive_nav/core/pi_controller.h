/// \file
/// The per-wheel speed loop of SPEC §1: a PI controller with output saturation, anti-windup and
/// an optional feed-forward term.
#pragma once

namespace diff_drive_nav
{
/// Gains and limits of one PI loop. The defaults are the tuned wheel-speed gains for the default
/// motor model (config/motor_driver.yaml explains the pole placement).
struct PiParams
{
  double kp = 1.4815;          ///< Proportional gain [V per rad/s], >= 0
  double ki = 14.815;          ///< Integral gain [V per rad], >= 0
  double output_limit = 12.0;  ///< |output| <= output_limit (the supply voltage) [V], > 0
  double feed_forward = 0.0;   ///< Output per unit set-point [V per rad/s] (1 / K), >= 0; 0 = off

  /// Throws std::invalid_argument naming the first parameter that breaks its rule.
  void validate() const;
};

/// A discrete PI controller u = ff * r + kp e + ki integral(e), saturated to +-output_limit.
/// Anti-windup by integrator clamping: |ki * integral| <= output_limit, so however long the
/// output saturates, the integral never holds more than the supply voltage and unwinds quickly.
/// (Freezing the integrator while saturated, the other common choice, leaves it empty after a
/// saturated rise and adds a slow tail on the motor's time constant to every large step.)
class PiController
{
public:
  explicit PiController(const PiParams& params = PiParams());

  /// One control step.
  /// \param setpoint  Wanted value r (wheel speed [rad/s])
  /// \param measured  Measured value y [rad/s]
  /// \param dt        Time since the previous step [s], >= 0 (0 only evaluates)
  /// \return The saturated output u [V]
  double update(double setpoint, double measured, double dt);

  /// Clears the integrator (the robot was commanded to stop, or the command timed out).
  void reset() { integral_ = 0.0; }

  /// The integrated error [rad]; ki * integral() is the integral part of the output [V],
  /// within +-output_limit.
  double integral() const { return integral_; }

  const PiParams& params() const { return params_; }

private:
  PiParams params_;
  double integral_ = 0.0;
};

}  // namespace diff_drive_nav
