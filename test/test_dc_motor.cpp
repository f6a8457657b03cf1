#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "diff_drive_nav/core/dc_motor.h"

namespace diff_drive_nav
{
namespace
{
const DcMotorParams kMotor;  // K = 1.5 rad/s/V, tau = 0.1 s, 12 V

TEST(DcMotor, StepFromRestIsTheFirstOrderResponse)
{
  const double u = 4.0;
  for (const double t : {0.001, 0.05, 0.1, 0.3, 1.0})
  {
    const MotorStep step = stepMotor(kMotor, 0.0, u, t);
    const double steady = kMotor.gain * u;
    const double decay = std::exp(-t / kMotor.time_constant);
    EXPECT_NEAR(step.speed, steady * (1.0 - decay), 1e-12) << t;
    EXPECT_NEAR(step.angle, steady * (t - kMotor.time_constant * (1.0 - decay)), 1e-12) << t;
  }
}

TEST(DcMotor, ManySmallStepsEqualOneLargeStep)
{
  // The solution is exact, so the step size does not matter.
  const double u = -7.5, initial = 3.0, total = 0.37;
  const MotorStep once = stepMotor(kMotor, initial, u, total);
  double speed = initial, angle = 0.0;
  for (int k = 0; k < 370; ++k)
  {
    const MotorStep step = stepMotor(kMotor, speed, u, total / 370);
    speed = step.speed;
    angle += step.angle;
  }
  EXPECT_NEAR(speed, once.speed, 1e-10);
  EXPECT_NEAR(angle, once.angle, 1e-10);
}

TEST(DcMotor, VoltageIsSaturatedToTheSupply)
{
  const MotorStep step = stepMotor(kMotor, 0.0, 100.0, 10.0);
  EXPECT_NEAR(step.speed, kMotor.gain * kMotor.max_voltage, 1e-9);
  EXPECT_EQ(saturateVoltage(kMotor, -30.0), -kMotor.max_voltage);
  EXPECT_EQ(saturateVoltage(kMotor, 3.0), 3.0);
}

TEST(DcMotor, NanVoltageCoasts)
{
  EXPECT_EQ(saturateVoltage(kMotor, std::numeric_limits<double>::quiet_NaN()), 0.0);
  const MotorStep step = stepMotor(kMotor, 10.0, std::numeric_limits<double>::quiet_NaN(), 0.1);
  EXPECT_NEAR(step.speed, 10.0 * std::exp(-1.0), 1e-12);
}

TEST(DcMotor, ZeroStepChangesNothing)
{
  const MotorStep step = stepMotor(kMotor, 2.0, 12.0, 0.0);
  EXPECT_EQ(step.speed, 2.0);
  EXPECT_EQ(step.angle, 0.0);
}

TEST(DcMotor, RejectsBadParameters)
{
  DcMotorParams params;
  params.time_constant = 0.0;
  EXPECT_THROW(params.validate(), std::invalid_argument);
  params = DcMotorParams();
  params.gain = -1.0;
  EXPECT_THROW(params.validate(), std::invalid_argument);
  EXPECT_NO_THROW(DcMotorParams().validate());
}

}  // namespace
}  // namespace diff_drive_nav
