// The control laws of SPEC §4 as pure functions: error coordinates against hand-computed cases,
// the laws' Lyapunov derivatives against their closed forms, gain validation and the limiter.
#include <gtest/gtest.h>

#include "expect_rejected.h"

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include "diff_drive_nav/core/control_laws.h"
#include "diff_drive_nav/core/kinematics.h"
#include "diff_drive_nav/core/motion_controller.h"
#include "diff_drive_nav/core/twist_limiter.h"

namespace diff_drive_nav
{
namespace
{
constexpr double kExact = 1e-12;  // closed-form results, a few roundings off

// --- Gain validation ---------------------------------------------------------------------------

TEST(PointToPointGains, DefaultsMeetTheStabilityConditions)
{
  EXPECT_NO_THROW(PointToPointGains().validate());
}

TEST(PointToPointGains, RejectsEachBrokenStabilityCondition)
{
  PointToPointGains gains;
  gains.k_rho = 0.0;
  expectRejected(gains, "k_rho");
  gains = PointToPointGains();
  gains.k_beta = 0.5;
  expectRejected(gains, "k_beta = 0.5: must be < 0");
  gains.k_beta = 0.0;
  expectRejected(gains, "k_beta = 0: must be < 0");
  gains = PointToPointGains();
  gains.k_alpha = gains.k_rho;  // k_alpha - k_rho = 0: on the stability boundary
  expectRejected(gains, "k_alpha = 1: must be > k_rho = 1");
  gains.k_alpha = std::numeric_limits<double>::quiet_NaN();
  expectRejected(gains, "k_alpha = nan: must be > k_rho = 1");
}

TEST(LyapunovGains, RejectsNonPositiveGains)
{
  EXPECT_NO_THROW(LyapunovGains().validate());
  LyapunovGains gains;
  gains.k_v = -1.0;
  expectRejected(gains, "k_v");
  gains = LyapunovGains();
  gains.k_omega = 0.0;
  expectRejected(gains, "k_omega");
}

TEST(TrackingGains, RejectsNonPositiveGains)
{
  EXPECT_NO_THROW(TrackingGains().validate());
  for (const std::string name : {"k1", "k3", "k4"})
  {
    TrackingGains gains;
    (name == "k1" ? gains.k1 : name == "k3" ? gains.k3 : gains.k4) = 0.0;
    expectRejected(gains, name);
  }
}

TEST(ControllerParams, RejectsBadTolerancesAndBands)
{
  EXPECT_NO_THROW(ControllerParams().validate());
  ControllerParams params;
  params.xy_tolerance = 0.0;
  expectRejected(params, "xy_tolerance");
  params = ControllerParams();
  params.yaw_tolerance = -0.1;
  expectRejected(params, "yaw_tolerance");
  params = ControllerParams();
  params.reverse_hysteresis = M_PI / 2.0;  // a band this wide would never let it switch
  expectRejected(params, "reverse_hysteresis");
  params = ControllerParams();
  params.start_turn_threshold = 0.0;
  expectRejected(params, "start_turn_threshold");
  params = ControllerParams();
  params.limits.acceleration.max_linear = -1.0;
  expectRejected(params, "max_linear_acceleration");
  params = ControllerParams();
  params.point_to_point.k_beta = 1.0;  // nested gain sets are validated too
  expectRejected(params, "k_beta");
}

TEST(ControlMode, NamesRoundTripAndUnknownNamesAreRejected)
{
  for (const ControlMode mode :
       {ControlMode::kTracking, ControlMode::kPointToPoint, ControlMode::kLyapunov})
    EXPECT_EQ(parseControlMode(toString(mode)), mode);
  expectInvalidArgumentNaming([] { parseControlMode("pure_pursuit"); }, "mode = 'pure_pursuit'");
}

// --- Point-to-point error and law (SPEC §4.1) --------------------------------------------------

TEST(PolarError, HandComputedForwardCase)
{
  // Goal at (1, 1) facing +y, robot at the origin facing +x.
  const PolarError error =
      polarError({0.0, 0.0, 0.0}, {1.0, 1.0, M_PI / 2.0}, DriveDirection::kForward);
  EXPECT_NEAR(error.rho, std::sqrt(2.0), kExact);
  EXPECT_NEAR(error.alpha, M_PI / 4.0, kExact);
  EXPECT_NEAR(error.beta, M_PI / 2.0 - M_PI / 4.0, kExact);
}

TEST(PolarError, GoalBehindIsStraightAheadOfTheReversedRobot)
{
  // Goal 1 m behind, same heading: forward the bearing is pi; for the reversed robot it is 0
  // and there is no heading left to turn.
  const Pose2D robot{2.0, 1.0, 0.3};
  const Pose2D goal{2.0 - std::cos(0.3), 1.0 - std::sin(0.3), 0.3};
  EXPECT_NEAR(std::abs(polarError(robot, goal, DriveDirection::kForward).alpha), M_PI, kExact);
  const PolarError backward = polarError(robot, goal, DriveDirection::kBackward);
  EXPECT_NEAR(backward.rho, 1.0, kExact);
  EXPECT_NEAR(backward.alpha, 0.0, kExact);
  EXPECT_NEAR(backward.beta, 0.0, kExact);
}

TEST(PointToPointLaw, IsTheLinearLawAndReversesV)
{
  const PointToPointGains gains{2.0, 5.0, -1.5};
  const PolarError error{0.4, 0.2, -0.1};
  const Twist2D forward = pointToPointLaw(error, DriveDirection::kForward, gains);
  EXPECT_NEAR(forward.v, 2.0 * 0.4, kExact);
  EXPECT_NEAR(forward.omega, 5.0 * 0.2 + 1.5 * 0.1, kExact);
  const Twist2D backward = pointToPointLaw(error, DriveDirection::kBackward, gains);
  EXPECT_NEAR(backward.v, -forward.v, kExact);
  EXPECT_NEAR(backward.omega, forward.omega, kExact);
}

/// d/dt of the polar error of a robot moving with `twist`, by central differences of
/// polarError along the exact unicycle motion (the goal is fixed).
PolarError polarRate(const Pose2D& pose, const Pose2D& goal, const Twist2D& twist,
                     DriveDirection direction)
{
  constexpr double kStep = 1e-6;
  const PolarError ahead = polarError(integrateUnicycle(pose, twist, kStep), goal, direction);
  const PolarError behind = polarError(integrateUnicycle(pose, twist, -kStep), goal, direction);
  return {(ahead.rho - behind.rho) / (2 * kStep), (ahead.alpha - behind.alpha) / (2 * kStep),
          (ahead.beta - behind.beta) / (2 * kStep)};
}

TEST(PolarError, RatesMatchTheCorrectedPolarKinematics)
{
  // SPEC §4.1 (with the fix rho_dot = -v cos(alpha), not cos(theta)).
  constexpr double kDifferenceTolerance = 1e-6;
  std::mt19937 generator(3);
  std::uniform_real_distribution<double> coordinate(-2.0, 2.0);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  for (int trial = 0; trial < 200; ++trial)
  {
    const Pose2D pose{coordinate(generator), coordinate(generator), angle(generator)};
    const Pose2D goal{coordinate(generator), coordinate(generator), angle(generator)};
    const Twist2D twist{coordinate(generator), coordinate(generator)};
    const PolarError error = polarError(pose, goal, DriveDirection::kForward);
    if (error.rho < 0.1 || std::abs(std::abs(error.alpha) - M_PI) < 0.01)
      continue;  // away from the singular origin and the wrap of alpha
    const PolarError rate = polarRate(pose, goal, twist, DriveDirection::kForward);
    const double sin_over_rho = std::sin(error.alpha) / error.rho;
    EXPECT_NEAR(rate.rho, -twist.v * std::cos(error.alpha), kDifferenceTolerance);
    EXPECT_NEAR(rate.alpha, twist.v * sin_over_rho - twist.omega, kDifferenceTolerance);
    EXPECT_NEAR(rate.beta, -twist.v * sin_over_rho, kDifferenceTolerance);
  }
}

// --- Lyapunov law (SPEC §4.2) ------------------------------------------------------------------

TEST(LyapunovLaw, DerivativeOfVIsTheClosedFormAndNonPositive)
{
  // dV/dt along the closed loop, from the polar kinematics, equals
  // -k_v rho^2 cos^2(alpha) - k_omega alpha^2 at every state (the note's corrected form).
  const LyapunovGains gains{0.8, 2.5};
  std::mt19937 generator(11);
  std::uniform_real_distribution<double> distance(0.01, 5.0);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  for (int trial = 0; trial < 1000; ++trial)
  {
    const PolarError error{distance(generator), angle(generator), 0.0};
    const Twist2D twist = lyapunovLaw(error, gains);
    const double rho_dot = -twist.v * std::cos(error.alpha);
    const double alpha_dot = twist.v * std::sin(error.alpha) / error.rho - twist.omega;
    const double v_dot = error.rho * rho_dot + error.alpha * alpha_dot;
    const double cos_alpha = std::cos(error.alpha);
    const double expected = -gains.k_v * error.rho * error.rho * cos_alpha * cos_alpha -
                            gains.k_omega * error.alpha * error.alpha;
    EXPECT_NEAR(v_dot, expected, 1e-9 * (1.0 + std::abs(expected)));
    EXPECT_LE(v_dot, 1e-12);
  }
}

TEST(LyapunovLaw, DrivesBackwardsWhenTheGoalIsBehind)
{
  const Twist2D twist = lyapunovLaw({1.0, 0.9 * M_PI, 0.0}, LyapunovGains());
  EXPECT_LT(twist.v, 0.0);
}

// --- Turning in place ---------------------------------------------------------------------------

TEST(TurnInPlace, FullRateFarAwayThenTheBrakingCurveThenTheLinearLaw)
{
  TurnProfile profile;
  profile.lag = 0.0;
  const double band = profile.stop_band;
  EXPECT_NEAR(turnInPlaceRate(2.0, 0.0, profile), profile.max_rate, kExact);
  // Within max_rate^2 / (2 braking) of the band: the rate from which braking stops at the band.
  EXPECT_NEAR(turnInPlaceRate(0.3, 0.0, profile), std::sqrt(2.0 * profile.braking * (0.3 - band)),
              kExact);
  // Next to the band and inside it the linear law is faster: it finishes the turn.
  EXPECT_NEAR(turnInPlaceRate(band + 1e-4, 0.0, profile), profile.gain * (band + 1e-4), kExact);
  EXPECT_NEAR(turnInPlaceRate(0.5 * band, 0.0, profile), profile.gain * 0.5 * band, kExact);
  EXPECT_EQ(turnInPlaceRate(0.0, 0.0, profile), 0.0);
}

TEST(TurnInPlace, IsOddInTheError)
{
  const TurnProfile profile;
  for (const double error : {0.01, 0.1, 0.4, 1.0, 3.0})
    for (const double previous : {0.0, 0.5, 2.0})
      EXPECT_NEAR(turnInPlaceRate(-error, -previous, profile),
                  -turnInPlaceRate(error, previous, profile), kExact)
          << "error " << error << ", previous rate " << previous;
}

TEST(TurnInPlace, BrakesOnTheErrorTheLaggingWheelsWillLeave)
{
  TurnProfile profile;
  profile.lag = 0.05;
  profile.stop_band = 0.0;
  // Still turning at 2 rad/s, the wheels cover 0.1 rad before a new rate takes: the braking
  // curve is that of 0.3 - 0.1 rad.
  EXPECT_NEAR(turnInPlaceRate(0.3, 2.0, profile), std::sqrt(2.0 * profile.braking * 0.2), kExact);
  // They would pass the target within the lag: only the linear law is left.
  EXPECT_NEAR(turnInPlaceRate(0.05, 2.0, profile), profile.gain * 0.05, kExact);
  // From rest the prediction is the error itself.
  EXPECT_NEAR(turnInPlaceRate(0.3, 0.0, profile), std::sqrt(2.0 * profile.braking * 0.3), kExact);
}

TEST(TurnInPlace, UnlimitedBrakingLeavesTheRateLimitAndTheLinearLaw)
{
  TurnProfile profile;
  profile.braking = std::numeric_limits<double>::infinity();
  EXPECT_NEAR(turnInPlaceRate(0.5, 0.0, profile), profile.max_rate, kExact);
  // Inside the band the linear law; no 0 * inf anywhere.
  EXPECT_NEAR(turnInPlaceRate(0.01, 0.0, profile), profile.gain * 0.01, kExact);
  EXPECT_EQ(turnInPlaceRate(0.0, 1.0, profile), 0.0);
}

// --- Tracking law (SPEC §4.3) ------------------------------------------------------------------

TEST(TrackingError, HandComputedCase)
{
  // Robot at (1, 0) facing +y; the reference at the origin facing +x lies 1 m to the robot's
  // left, so the robot is 1 m to the right (e2 = -1) and level with it along its heading.
  const TrackingError error = trackingError({1.0, 0.0, M_PI / 2.0}, {0.0, 0.0, 0.0});
  EXPECT_NEAR(error.e1, 0.0, kExact);
  EXPECT_NEAR(error.e2, -1.0, kExact);
  EXPECT_NEAR(error.e3, M_PI / 2.0, kExact);
}

TEST(Sinc, AccurateAcrossTheSeriesThreshold)
{
  EXPECT_NEAR(sinc(0.0), 1.0, kExact);
  EXPECT_NEAR(sinc(M_PI), 0.0, kExact);
  EXPECT_NEAR(sinc(-M_PI / 2.0), 2.0 / M_PI, kExact);
  for (const double x : {1e-12, 1e-8, 9.99e-5, 1.001e-4, 1e-3, 0.5})
  {
    const long double exact = std::sin(static_cast<long double>(x)) / x;
    EXPECT_NEAR(sinc(x), static_cast<double>(exact), 1e-15) << "x = " << x;
    EXPECT_NEAR(sinc(-x), sinc(x), 0.0);
  }
}

TEST(TrackingLaw, ZeroErrorGivesTheReferenceSpeeds)
{
  const ReferenceState reference{{1.0, 2.0, 0.5}, 0.4, -0.3};
  const Twist2D twist = trackingLaw({0.0, 0.0, 0.0}, reference, TrackingGains());
  EXPECT_NEAR(twist.v, 0.4, kExact);
  EXPECT_NEAR(twist.omega, -0.3, kExact);
}

TEST(TrackingLaw, DerivativeOfVIsTheCorrectedClosedForm)
{
  // With the error dynamics of SPEC §4.3, V = k4/2 (e1^2 + e2^2) + e3^2/2 decreases at
  // -k4 k1 e1^2 - k3 e3^2 (the note prints -k4 e3^2 for the last term).
  const TrackingGains gains{1.5, 2.0, 7.0};
  std::mt19937 generator(5);
  std::uniform_real_distribution<double> offset(-1.0, 1.0);
  std::uniform_real_distribution<double> angle(-3.0, 3.0);
  for (int trial = 0; trial < 1000; ++trial)
  {
    const TrackingError e{offset(generator), offset(generator), angle(generator)};
    const ReferenceState reference{{}, offset(generator), offset(generator)};
    const Twist2D twist = trackingLaw(e, reference, gains);
    const double e1_dot = twist.omega * e.e2 + twist.v - reference.v * std::cos(e.e3);
    const double e2_dot = -twist.omega * e.e1 + reference.v * std::sin(e.e3);
    const double e3_dot = twist.omega - reference.omega;
    const double v_dot = gains.k4 * (e.e1 * e1_dot + e.e2 * e2_dot) + e.e3 * e3_dot;
    const double expected = -gains.k4 * gains.k1 * e.e1 * e.e1 - gains.k3 * e.e3 * e.e3;
    EXPECT_NEAR(v_dot, expected, 1e-9 * (1.0 + std::abs(expected)));
  }
}

// --- Output limiter ----------------------------------------------------------------------------

TEST(TwistLimiter, SpeedLimitsKeepTheCurvature)
{
  const TwistLimits limits;  // 0.5 m/s, 2 rad/s, 15 rad/s wheels, r = 0.05, l = 0.15
  const Twist2D requested{3.0, 4.0};
  const Twist2D limited = limitSpeed(requested, limits);
  EXPECT_LE(std::abs(limited.v), limits.max_linear_speed + kExact);
  EXPECT_LE(std::abs(limited.omega), limits.max_angular_speed + kExact);
  const WheelSpeeds wheels = inverseKinematics(limits.geometry, limited);
  EXPECT_LE(std::max(std::abs(wheels.right), std::abs(wheels.left)), limits.max_wheel_speed + 1e-9);
  EXPECT_NEAR(limited.omega / limited.v, requested.omega / requested.v, 1e-12);
}

TEST(TwistLimiter, WheelLimitBindsWhenBothBodyLimitsAreMet)
{
  // v = 0.5 and omega = 2 are each at their limit, but the outer wheel would need
  // (0.5 + 0.15 * 2) / 0.05 = 16 rad/s > 15: both scale by 15 / 16.
  const Twist2D limited = limitSpeed({0.5, 2.0}, TwistLimits());
  EXPECT_NEAR(limited.v, 0.5 * 15.0 / 16.0, kExact);
  EXPECT_NEAR(limited.omega, 2.0 * 15.0 / 16.0, kExact);
}

TEST(TwistLimiter, AccelerationLimitBoundsTheChangePerCycle)
{
  TwistLimits limits;
  limits.acceleration = {1.0, 4.0};
  const double dt = 0.02;
  const Twist2D limited = limitTwist({0.5, 0.0}, {0.0, 0.0}, dt, limits);
  EXPECT_NEAR(limited.v, 1.0 * dt, kExact);
  EXPECT_NEAR(limited.omega, 0.0, kExact);
  limits.acceleration = {0.0, 0.0};  // off
  const Twist2D unlimited = limitTwist({0.5, 1.0}, {0.0, 0.0}, dt, limits);
  EXPECT_NEAR(unlimited.v, 0.5, kExact);
  EXPECT_NEAR(unlimited.omega, 1.0, kExact);
}

}  // namespace
}  // namespace diff_drive_nav
