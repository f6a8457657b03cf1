#include <gtest/gtest.h>

#include <cmath>

#include "diff_drive_nav/core/angles.h"
#include "diff_drive_nav/core/wheel_odometry.h"

namespace diff_drive_nav
{
namespace
{
const DiffDriveGeometry kGeometry{0.05, 0.15};  // r = 5 cm, l = 15 cm
constexpr double kTolerance = 1e-9;

TEST(WheelOdometry, FirstSampleOnlySetsTheReference)
{
  WheelOdometry odometry(kGeometry);
  EXPECT_FALSE(odometry.update({123.0, -45.0}, 0.01));
  EXPECT_EQ(odometry.pose().x, 0.0);
  EXPECT_EQ(odometry.pose().y, 0.0);
  EXPECT_TRUE(odometry.update({123.0, -45.0}, 0.01));
  EXPECT_EQ(odometry.pose().x, 0.0);
}

TEST(WheelOdometry, EqualIncrementsDriveStraight)
{
  WheelOdometry odometry(kGeometry);
  odometry.update({0.0, 0.0}, 0.0);
  for (int k = 1; k <= 100; ++k)
    odometry.update({0.1 * k, 0.1 * k}, 0.01);
  EXPECT_NEAR(odometry.pose().x, 10.0 * kGeometry.wheel_radius, kTolerance);
  EXPECT_NEAR(odometry.pose().y, 0.0, kTolerance);
  EXPECT_NEAR(odometry.twist().v, 0.1 * kGeometry.wheel_radius / 0.01, kTolerance);
  EXPECT_NEAR(odometry.distance(), 0.5, kTolerance);
}

TEST(WheelOdometry, ArcIsExactForAnyNumberOfSamples)
{
  // An arc of radius R turning dtheta to the left: the right wheel runs on R + l, the left on
  // R - l. Exact-arc integration lands on the circle whatever the sampling.
  const double radius = 0.6, turn = 2.5;
  const double right_total = (radius + kGeometry.half_axle) * turn / kGeometry.wheel_radius;
  const double left_total = (radius - kGeometry.half_axle) * turn / kGeometry.wheel_radius;
  for (const int samples : {1, 3, 100})
  {
    WheelOdometry odometry(kGeometry);
    odometry.reset({1.0, 2.0, 0.5});
    odometry.update({0.0, 0.0}, 0.0);
    for (int k = 1; k <= samples; ++k)
      odometry.update({right_total * k / samples, left_total * k / samples}, 0.01);
    // In the start frame: (R sin(turn), R (1 - cos(turn))), rotated by the start heading 0.5.
    const double fx = radius * std::sin(turn), fy = radius * (1.0 - std::cos(turn));
    EXPECT_NEAR(odometry.pose().x, 1.0 + std::cos(0.5) * fx - std::sin(0.5) * fy, kTolerance);
    EXPECT_NEAR(odometry.pose().y, 2.0 + std::sin(0.5) * fx + std::cos(0.5) * fy, kTolerance);
    EXPECT_NEAR(odometry.pose().theta, wrapAngle(0.5 + turn), kTolerance);
    EXPECT_NEAR(odometry.distance(), radius * turn, kTolerance);
  }
}

TEST(WheelOdometry, OppositeIncrementsTurnInPlace)
{
  WheelOdometry odometry(kGeometry);
  odometry.update({0.0, 0.0}, 0.0);
  // A half turn: each wheel runs pi * l on the ground.
  const double wheel = M_PI * kGeometry.half_axle / kGeometry.wheel_radius;
  odometry.update({wheel, -wheel}, 1.0);
  EXPECT_NEAR(std::abs(odometry.pose().theta), M_PI, kTolerance);
  EXPECT_NEAR(odometry.pose().x, 0.0, kTolerance);
  EXPECT_NEAR(odometry.pose().y, 0.0, kTolerance);
  EXPECT_NEAR(odometry.twist().omega, M_PI, kTolerance);
}

TEST(WheelOdometry, ResetForgetsTheReference)
{
  WheelOdometry odometry(kGeometry);
  odometry.update({0.0, 0.0}, 0.0);
  odometry.update({10.0, 10.0}, 1.0);
  odometry.reset();
  EXPECT_FALSE(odometry.update({50.0, 50.0}, 1.0));  // no jump from 10 to 50
  odometry.update({52.0, 52.0}, 1.0);
  EXPECT_NEAR(odometry.pose().x, 2.0 * kGeometry.wheel_radius, kTolerance);
}

}  // namespace
}  // namespace diff_drive_nav
