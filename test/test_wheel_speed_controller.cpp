#include <gtest/gtest.h>

#include <cmath>

#include "diff_drive_nav/core/diff_drive_simulation.h"
#include "diff_drive_nav/core/kinematics.h"
#include "diff_drive_nav/core/wheel_speed_controller.h"

namespace diff_drive_nav
{
namespace
{
const RobotParams kRobot;

TEST(WheelSpeedController, SetPointsAreTheWheelSpeedTransform)
{
  WheelSpeedController controller(kRobot, PiParams(), AccelerationLimits());
  controller.update({0.3, 0.5}, {0.0, 0.0}, 0.01);
  const WheelSpeeds expected = inverseKinematics(kRobot.geometry(), {0.3, 0.5});
  EXPECT_NEAR(controller.setpoints().right, expected.right, 1e-12);
  EXPECT_NEAR(controller.setpoints().left, expected.left, 1e-12);
}

TEST(WheelSpeedController, SaturationKeepsTheCurvature)
{
  WheelSpeedController controller(kRobot, PiParams(), AccelerationLimits());
  // Far beyond every limit: v 0.5 m/s and 2 rad/s (robot.yaml), 15 rad/s per wheel.
  controller.update({3.0, 4.0}, {0.0, 0.0}, 0.01);
  const Twist2D limited = controller.limitedTwist();
  EXPECT_NEAR(limited.omega / limited.v, 4.0 / 3.0, 1e-9);
  EXPECT_LE(std::abs(controller.setpoints().right), kRobot.max_wheel_speed + 1e-9);
  EXPECT_LE(std::abs(controller.setpoints().left), kRobot.max_wheel_speed + 1e-9);
  EXPECT_LE(std::abs(limited.v), kRobot.max_linear_speed + 1e-9);
}

TEST(WheelSpeedController, StopCommandHoldsTheIntegratorsAtZero)
{
  WheelSpeedController controller(kRobot, PiParams(), AccelerationLimits());
  for (int k = 0; k < 20; ++k)
    controller.update({0.3, 0.0}, {0.0, 0.0}, 0.01);
  EXPECT_GT(controller.rightLoop().integral(), 0.0);
  const WheelVoltages braking = controller.update({0.0, 0.0}, {4.0, 4.0}, 0.01);
  EXPECT_EQ(controller.rightLoop().integral(), 0.0);
  EXPECT_EQ(controller.leftLoop().integral(), 0.0);
  EXPECT_NEAR(braking.right, -PiParams().kp * 4.0, 1e-9);  // proportional braking only
}

TEST(WheelSpeedController, ResetStopsAtOnceEvenWithAnAccelerationRamp)
{
  WheelSpeedController controller(kRobot, PiParams(), AccelerationLimits{0.5, 1.0});
  for (int k = 0; k < 100; ++k)
    controller.update({0.3, 0.0}, {0.0, 0.0}, 0.01);
  EXPECT_NEAR(controller.limitedTwist().v, 0.3, 1e-9);
  controller.reset();
  EXPECT_EQ(controller.limitedTwist().v, 0.0);
  EXPECT_EQ(controller.rightLoop().integral(), 0.0);
  // From rest the ramp starts again: 0.5 m/s^2 * 0.01 s.
  controller.update({0.3, 0.0}, {0.0, 0.0}, 0.01);
  EXPECT_NEAR(controller.limitedTwist().v, 0.005, 1e-9);
}

TEST(WheelSpeedController, ClosedLoopOnTheMotorModelReachesTheCommand)
{
  SimulationParams params;
  params.encoder.noise = 0.0;
  DiffDriveSimulation robot(params, Pose2D());
  WheelSpeedController controller(kRobot, PiParams(), AccelerationLimits());
  for (int k = 0; k < 100; ++k)  // 1 s at 100 Hz, 4 physics steps each
  {
    const WheelVoltages u = controller.update({0.3, 0.5}, robot.wheelSpeeds(), 0.01);
    for (int i = 0; i < 4; ++i)
      robot.stepMotors(u, 0.0025);
  }
  EXPECT_NEAR(robot.twist().v, 0.3, 0.003);
  EXPECT_NEAR(robot.twist().omega, 0.5, 0.005);
}

}  // namespace
}  // namespace diff_drive_nav
