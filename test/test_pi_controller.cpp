#include <gtest/gtest.h>

#include "expect_rejected.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "diff_drive_nav/core/dc_motor.h"
#include "diff_drive_nav/core/pi_controller.h"

namespace diff_drive_nav
{
namespace
{
const DcMotorParams kMotor;               // K = 1.5 rad/s/V, tau = 0.1 s, 12 V
constexpr double kClosedLoopTau = 0.045;  // tau_c of the pole-placement design [s]

/// Pole placement on the first-order plant: the PI zero cancels the motor pole, leaving the
/// closed loop 1 / (tau_c s + 1).
PiParams cancellingGains()
{
  PiParams params;
  params.kp = kMotor.time_constant / (kMotor.gain * kClosedLoopTau);
  params.ki = params.kp / kMotor.time_constant;
  params.output_limit = kMotor.max_voltage;
  return params;
}

TEST(PiController, DefaultGainsAreThePolePlacementDesign)
{
  const PiParams defaults;
  const PiParams designed = cancellingGains();
  EXPECT_NEAR(defaults.kp, designed.kp, 1e-3);
  EXPECT_NEAR(defaults.ki, designed.ki, 1e-2);
  EXPECT_NO_THROW(defaults.validate());
}

TEST(PiController, StepResponseMatchesTheFirstOrderClosedLoop)
{
  PiController pi(cancellingGains());
  const double setpoint = 5.0;  // kp * 5 = 7.4 V: the loop stays linear
  const double dt = 1e-4;
  double speed = 0.0;
  double worst = 0.0;
  for (int k = 0; k < 4000; ++k)  // 0.4 s = 10 tau_c
  {
    const double t = k * dt;
    const double analytic = setpoint * (1.0 - std::exp(-t / kClosedLoopTau));
    worst = std::max(worst, std::abs(speed - analytic));
    const double u = pi.update(setpoint, speed, dt);
    EXPECT_LE(std::abs(u), kMotor.max_voltage);
    speed = stepMotor(kMotor, speed, u, dt).speed;
  }
  // The sampled loop lags the continuous one by about one step: 5 rad/s * dt / tau_c = 0.011.
  EXPECT_LT(worst, 0.02);
  EXPECT_NEAR(speed, setpoint, 1e-3);
}

TEST(PiController, OutputIsSaturated)
{
  PiController pi(cancellingGains());
  EXPECT_NEAR(pi.update(100.0, 0.0, 0.01), kMotor.max_voltage, 1e-12);
  EXPECT_NEAR(pi.update(-100.0, 0.0, 0.01), -kMotor.max_voltage, 1e-12);
}

TEST(PiController, IntegratorDoesNotWindUpWhileSaturated)
{
  const PiParams gains = cancellingGains();
  PiController pi(gains);
  const double dt = 1e-3;
  double speed = 0.0;
  // 30 rad/s is out of reach (K * 12 V = 18 rad/s): the output stays saturated for 2 s, during
  // which a plain integrator would collect 12 rad/s * 2 s = 24 rad (400 V of integral part).
  for (int k = 0; k < 2000; ++k)
  {
    const double u = pi.update(30.0, speed, dt);
    EXPECT_NEAR(u, kMotor.max_voltage, 1e-12);
    speed = stepMotor(kMotor, speed, u, dt).speed;
  }
  EXPECT_NEAR(speed, 18.0, 1e-3);
  EXPECT_LE(gains.ki * pi.integral(), kMotor.max_voltage + 1e-9);

  // Back to a reachable set-point: reached within 0.2 s (to 2 % of the 13 rad/s step), neither
  // held up by a wound-up integral nor undershooting.
  double lowest = speed, settled_at = 0.0;
  for (int k = 1; k <= 1000; ++k)
  {
    speed = stepMotor(kMotor, speed, pi.update(5.0, speed, dt), dt).speed;
    lowest = std::min(lowest, speed);
    if (std::abs(speed - 5.0) > 0.02 * 13.0)
      settled_at = k * dt;
  }
  EXPECT_NEAR(speed, 5.0, 1e-3);
  EXPECT_LT(settled_at, 0.2);
  EXPECT_GT(lowest, 5.0 - 0.05 * 13.0);
}

TEST(PiController, ResetClearsTheIntegrator)
{
  PiParams params = cancellingGains();
  PiController pi(params);
  for (int k = 0; k < 10; ++k)
    pi.update(1.0, 0.0, 0.01);
  EXPECT_NEAR(pi.integral(), 0.1, 1e-12);
  pi.reset();
  EXPECT_EQ(pi.integral(), 0.0);
  // After the reset only the proportional part is left.
  EXPECT_NEAR(pi.update(1.0, 0.0, 0.0), params.kp, 1e-12);
}

TEST(PiController, FeedForwardAddsTheSetPointTimesItsGain)
{
  PiParams params;
  params.kp = 0.0;
  params.ki = 0.0;
  params.feed_forward = 1.0 / kMotor.gain;
  PiController pi(params);
  EXPECT_NEAR(pi.update(6.0, 0.0, 0.01), 4.0, 1e-12);
  // Feed-forward alone drives the motor to the set-point (the model is exact).
  double speed = 0.0;
  for (int k = 0; k < 200; ++k)
    speed = stepMotor(kMotor, speed, pi.update(6.0, speed, 0.01), 0.01).speed;
  EXPECT_NEAR(speed, 6.0, 1e-6);
}

TEST(PiController, NonFiniteInputGivesZeroAndKeepsTheIntegrator)
{
  PiController pi(cancellingGains());
  pi.update(1.0, 0.0, 0.1);
  const double integral = pi.integral();
  EXPECT_EQ(pi.update(std::numeric_limits<double>::quiet_NaN(), 0.0, 0.1), 0.0);
  EXPECT_EQ(pi.update(1.0, std::numeric_limits<double>::infinity(), 0.1), 0.0);
  EXPECT_EQ(pi.integral(), integral);
}

TEST(PiController, RejectsBadParameters)
{
  const auto rejected = [](PiParams params, const std::string& name)
  { expectRejected(params, name); };
  PiParams params;
  params.kp = -1.0;
  rejected(params, "kp");
  params = PiParams();
  params.ki = std::numeric_limits<double>::quiet_NaN();
  rejected(params, "ki");
  params = PiParams();
  params.output_limit = 0.0;
  rejected(params, "output_limit");
  params = PiParams();
  params.feed_forward = -0.1;
  rejected(params, "feed_forward");
  EXPECT_THROW(PiController{params}, std::invalid_argument);
}

}  // namespace
}  // namespace diff_drive_nav
