#include "diff_drive_nav/core/control_laws.h"

#include <algorithm>
#include <cmath>

#include "diff_drive_nav/core/angles.h"
#include "diff_drive_nav/core/robot_params.h"
#include "diff_drive_nav/core/validation.h"

namespace diff_drive_nav
{
namespace
{
/// Below this |x| sinc(x) uses 1 - x^2/6 + x^4/120: its error there is below x^6/5040, far
/// under double precision, while sin(x)/x would lose digits to cancellation.
constexpr double kSincSeriesThreshold = 1e-4;
}  // namespace

void PointToPointGains::validate() const
{
  // The stability conditions of SPEC 4.1: the point-to-point closed loop is unstable otherwise.
  requirePositive("k_rho", k_rho);
  requireBelow("k_beta", k_beta, 0.0);
  requireAbove("k_alpha", k_alpha, k_rho, "k_rho");
}

double forwardBearing(const Pose2D& pose, const Pose2D& goal)
{
  return wrapAngle(std::atan2(goal.y - pose.y, goal.x - pose.x) - pose.theta);
}

PolarError polarError(const Pose2D& pose, const Pose2D& goal, DriveDirection direction)
{
  const double driving_heading =
      direction == DriveDirection::kForward ? pose.theta : pose.theta + M_PI;
  PolarError error;
  error.rho = std::hypot(goal.x - pose.x, goal.y - pose.y);
  error.alpha = wrapAngle(std::atan2(goal.y - pose.y, goal.x - pose.x) - driving_heading);
  error.beta = wrapAngle(goal.theta - pose.theta - error.alpha);
  return error;
}

Twist2D pointToPointLaw(const PolarError& error, DriveDirection direction,
                        const PointToPointGains& gains)
{
  const double v = gains.k_rho * error.rho;
  return {direction == DriveDirection::kForward ? v : -v,
          gains.k_alpha * error.alpha + gains.k_beta * error.beta};
}

void LyapunovGains::validate() const
{
  requirePositive("k_v", k_v);
  requirePositive("k_omega", k_omega);
}

Twist2D lyapunovLaw(const PolarError& error, const LyapunovGains& gains)
{
  const double cos_alpha = std::cos(error.alpha);
  return {gains.k_v * error.rho * cos_alpha,
          gains.k_omega * error.alpha + gains.k_v * cos_alpha * std::sin(error.alpha)};
}

double lyapunovFunction(const PolarError& error)
{
  return 0.5 * error.rho * error.rho + 0.5 * error.alpha * error.alpha;
}

void TrackingGains::validate() const
{
  requirePositive("k1", k1);
  requirePositive("k3", k3);
  requirePositive("k4", k4);
}

TrackingError trackingError(const Pose2D& pose, const Pose2D& reference)
{
  const double dx = pose.x - reference.x;
  const double dy = pose.y - reference.y;
  const double c = std::cos(pose.theta);
  const double s = std::sin(pose.theta);
  return {c * dx + s * dy, -s * dx + c * dy, angleDifference(pose.theta, reference.theta)};
}

double turnInPlaceRate(double heading_error, double previous_rate, const TurnProfile& profile)
{
  const double predicted = heading_error - previous_rate * profile.lag;
  // Passing the target within the lag: the braking curve asks for no rate at all.
  const double ahead = predicted * heading_error > 0.0 ? std::abs(predicted) : 0.0;
  const double braking_distance = std::max(0.0, ahead - profile.stop_band);
  double braking_rate = 0.0;
  if (braking_distance > 0.0)
    braking_rate = std::isinf(profile.braking)
                       ? profile.max_rate
                       : std::sqrt(2.0 * profile.braking * braking_distance);
  const double linear_rate = profile.gain * std::abs(heading_error);
  return std::copysign(std::min(profile.max_rate, std::max(linear_rate, braking_rate)),
                       heading_error);
}

double sinc(double x)
{
  if (std::abs(x) < kSincSeriesThreshold)
  {
    const double x2 = x * x;
    return 1.0 - x2 / 6.0 + x2 * x2 / 120.0;
  }
  return std::sin(x) / x;
}

Twist2D trackingLaw(const TrackingError& error, const ReferenceState& reference,
                    const TrackingGains& gains)
{
  const double u1 = -gains.k1 * error.e1;
  const double u2 = -gains.k4 * reference.v * sinc(error.e3) * error.e2 - gains.k3 * error.e3;
  return {u1 + reference.v * std::cos(error.e3), u2 + reference.omega};
}

}  // namespace diff_drive_nav
