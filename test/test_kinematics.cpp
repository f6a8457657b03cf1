#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "diff_drive_nav/core/angles.h"
#include "diff_drive_nav/core/kinematics.h"

namespace diff_drive_nav
{
namespace
{
constexpr double kTolerance = 1e-12;
const DiffDriveGeometry kGeometry{0.05, 0.15};  // r = 5 cm, l = 15 cm

TEST(ForwardKinematics, EqualWheelSpeedsDriveStraight)
{
  const Twist2D twist = forwardKinematics(kGeometry, {10.0, 10.0});
  EXPECT_NEAR(twist.v, 0.5, kTolerance);  // r * phi
  EXPECT_NEAR(twist.omega, 0.0, kTolerance);
}

TEST(ForwardKinematics, OppositeWheelSpeedsTurnInPlace)
{
  // Right forward, left backward: counter-clockwise rotation at r * phi / l.
  const Twist2D twist = forwardKinematics(kGeometry, {3.0, -3.0});
  EXPECT_NEAR(twist.v, 0.0, kTolerance);
  EXPECT_NEAR(twist.omega, 0.05 * 3.0 / 0.15, kTolerance);
}

TEST(ForwardKinematics, ArcOfKnownRadius)
{
  // On an arc of radius R about a centre to the left, the right wheel runs on R + l and the
  // left wheel on R - l, both at the same angular rate omega.
  const double radius = 0.6;
  const double omega = 0.5;
  const WheelSpeeds wheels{(radius + kGeometry.half_axle) * omega / kGeometry.wheel_radius,
                           (radius - kGeometry.half_axle) * omega / kGeometry.wheel_radius};
  const Twist2D twist = forwardKinematics(kGeometry, wheels);
  EXPECT_NEAR(twist.omega, omega, kTolerance);
  EXPECT_NEAR(twist.v / twist.omega, radius, kTolerance);
}

TEST(InverseKinematics, MatchesTheWheelSpeedTransform)
{
  const WheelSpeeds wheels = inverseKinematics(kGeometry, {0.3, 0.5});
  EXPECT_NEAR(wheels.right, (0.3 + 0.15 * 0.5) / 0.05, kTolerance);
  EXPECT_NEAR(wheels.left, (0.3 - 0.15 * 0.5) / 0.05, kTolerance);
}

TEST(Kinematics, ForwardOfInverseIsIdentityOnRandomInputs)
{
  std::mt19937 generator(42);
  std::uniform_real_distribution<double> speed(-2.0, 2.0);
  std::uniform_real_distribution<double> size(0.01, 0.5);
  for (int trial = 0; trial < 1000; ++trial)
  {
    const DiffDriveGeometry geometry{size(generator), size(generator)};
    const Twist2D twist{speed(generator), speed(generator)};
    const Twist2D round_trip = forwardKinematics(geometry, inverseKinematics(geometry, twist));
    EXPECT_NEAR(round_trip.v, twist.v, 1e-12);
    EXPECT_NEAR(round_trip.omega, twist.omega, 1e-12);
  }
}

TEST(SaturateWheelSpeeds, LeavesSpeedsWithinTheLimitAlone)
{
  const WheelSpeeds wheels = saturateWheelSpeeds({4.0, -7.0}, 10.0);
  EXPECT_NEAR(wheels.right, 4.0, kTolerance);
  EXPECT_NEAR(wheels.left, -7.0, kTolerance);
}

TEST(SaturateWheelSpeeds, ScalesBothWheelsAndKeepsTheCurvature)
{
  const Twist2D requested{1.0, 3.0};
  const WheelSpeeds raw = inverseKinematics(kGeometry, requested);
  const WheelSpeeds limited = saturateWheelSpeeds(raw, 10.0);
  // The faster wheel sits exactly on the limit ...
  EXPECT_NEAR(std::max(std::abs(limited.right), std::abs(limited.left)), 10.0, kTolerance);
  // ... and the body still follows the requested arc: omega / v unchanged.
  const Twist2D achieved = forwardKinematics(kGeometry, limited);
  EXPECT_NEAR(achieved.omega / achieved.v, requested.omega / requested.v, 1e-12);
  EXPECT_LT(achieved.v, requested.v);
}

TEST(SaturateWheelSpeeds, PreservesCurvatureOnRandomInputs)
{
  std::mt19937 generator(7);
  std::uniform_real_distribution<double> speed(-3.0, 3.0);
  for (int trial = 0; trial < 500; ++trial)
  {
    const Twist2D requested{speed(generator), speed(generator)};
    const WheelSpeeds limited = saturateWheelSpeeds(inverseKinematics(kGeometry, requested), 8.0);
    EXPECT_LE(std::abs(limited.right), 8.0 + kTolerance);
    EXPECT_LE(std::abs(limited.left), 8.0 + kTolerance);
    const Twist2D achieved = forwardKinematics(kGeometry, limited);
    // Same direction and same v : omega ratio (cross product zero, dot product positive).
    EXPECT_NEAR(achieved.v * requested.omega - achieved.omega * requested.v, 0.0, 1e-9);
    EXPECT_GE(achieved.v * requested.v + achieved.omega * requested.omega, 0.0);
  }
}

TEST(SaturateTwist, ScalesVAndOmegaTogether)
{
  const Twist2D limited = saturateTwist({1.0, 1.0}, 0.5, 2.0);
  EXPECT_NEAR(limited.v, 0.5, kTolerance);
  EXPECT_NEAR(limited.omega, 0.5, kTolerance);
  const Twist2D turning = saturateTwist({0.2, -4.0}, 0.5, 2.0);
  EXPECT_NEAR(turning.v, 0.1, kTolerance);
  EXPECT_NEAR(turning.omega, -2.0, kTolerance);
}

TEST(IntegrateUnicycle, StraightLine)
{
  const Pose2D end = integrateUnicycle({1.0, 2.0, M_PI / 4.0}, {0.5, 0.0}, 2.0);
  EXPECT_NEAR(end.x, 1.0 + std::cos(M_PI / 4.0), kTolerance);
  EXPECT_NEAR(end.y, 2.0 + std::sin(M_PI / 4.0), kTolerance);
  EXPECT_NEAR(end.theta, M_PI / 4.0, kTolerance);
}

TEST(IntegrateUnicycle, PureRotationStaysInPlace)
{
  const Pose2D end = integrateUnicycle({1.0, -1.0, 0.0}, {0.0, 1.0}, M_PI);
  EXPECT_NEAR(end.x, 1.0, kTolerance);
  EXPECT_NEAR(end.y, -1.0, kTolerance);
  EXPECT_NEAR(end.theta, M_PI, 1e-12);
}

TEST(IntegrateUnicycle, TinyTurnRateMatchesTheArcFormula)
{
  // Just below and above the series threshold the two branches agree.
  const double dt = 1.0;
  for (const double omega : {0.5 * kStraightLineTurnThreshold, 2.0 * kStraightLineTurnThreshold})
  {
    const Pose2D end = integrateUnicycle({0.0, 0.0, 0.0}, {1.0, omega}, dt);
    EXPECT_NEAR(end.x, 1.0, 1e-12);
    EXPECT_NEAR(end.y, omega / 2.0, 1e-15);
  }
}

/// The closed-form circle: start at the origin heading +x, centre at (0, R).
Pose2D circlePose(double radius, double omega, double t)
{
  return {radius * std::sin(omega * t), radius * (1.0 - std::cos(omega * t)), wrapAngle(omega * t)};
}

void expectOnCircle(int steps, double duration)
{
  const double radius = 0.6;
  const double omega = 0.5;
  const Twist2D twist{radius * omega, omega};
  Pose2D pose;
  const double dt = duration / steps;
  for (int i = 0; i < steps; ++i)
    pose = integrateUnicycle(pose, twist, dt);
  const Pose2D expected = circlePose(radius, omega, duration);
  EXPECT_NEAR(pose.x, expected.x, 1e-9);
  EXPECT_NEAR(pose.y, expected.y, 1e-9);
  EXPECT_NEAR(angleDifference(pose.theta, expected.theta), 0.0, 1e-9);
}

TEST(IntegrateUnicycle, ClosedFormCircleOverManySmallSteps)
{
  expectOnCircle(100000, 20.0);
}

TEST(IntegrateUnicycle, ClosedFormCircleOverAFewLargeSteps)
{
  expectOnCircle(3, 20.0);
}

TEST(IntegrateUnicycle, BackwardArc)
{
  // Driving backwards on the same circle retraces it.
  const Twist2D forward{0.3, 0.5};
  const Pose2D there = integrateUnicycle({0.2, 0.1, 0.3}, forward, 2.0);
  const Pose2D back = integrateUnicycle(there, {-0.3, -0.5}, 2.0);
  EXPECT_NEAR(back.x, 0.2, 1e-12);
  EXPECT_NEAR(back.y, 0.1, 1e-12);
  EXPECT_NEAR(back.theta, 0.3, 1e-12);
}

}  // namespace
}  // namespace diff_drive_nav
