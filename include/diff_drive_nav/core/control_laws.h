/// \file
/// The three control laws of SPEC §4 as pure functions of the error coordinates, with their gain
/// sets and the stability conditions each gain set must meet. Everything here is memory-less;
/// the sequencing (backward driving, goal reached, hand-offs) lives in motion_controller.h.
#pragma once

#include "diff_drive_nav/core/types.h"

namespace diff_drive_nav
{
// ---------------------------------------------------------------------------------------------
// Point-to-point, linear gains (SPEC §4.1)

/// Gains of the linear (rho, alpha, beta) law v = k_rho rho, omega = k_alpha alpha + k_beta beta.
struct PointToPointGains
{
  double k_rho = 1.0;    ///< Distance gain [1/s], > 0
  double k_alpha = 3.0;  ///< Bearing gain [1/s], > k_rho
  double k_beta = -1.0;  ///< Final-heading gain [1/s], < 0

  /// Throws std::invalid_argument naming the condition of SPEC §4.1 that is broken:
  /// k_rho > 0, k_beta < 0, k_alpha > k_rho (the linearised closed loop is stable iff all
  /// three hold), e.g. "k_beta = 0.5: must be < 0".
  void validate() const;
};

/// Which way the robot drives towards a point goal. Backward driving is the forward law applied
/// to the reversed robot (heading theta + pi) with v -> -v.
enum class DriveDirection
{
  kForward,
  kBackward
};

/// Polar error coordinates of a pose with respect to a goal (SPEC §4.1), all angles wrapped to
/// (-pi, pi]. For DriveDirection::kBackward they are those of the reversed robot.
struct PolarError
{
  double rho = 0.0;    ///< Distance to the goal [m], >= 0
  double alpha = 0.0;  ///< Bearing of the goal relative to the (driving) heading [rad]
  double beta = 0.0;   ///< -theta - alpha + theta_ref: heading still to turn after arrival [rad]
};

/// The polar error of SPEC §4.1: rho = |goal - pose|, alpha = atan2(dy, dx) - theta,
/// beta = theta_ref - theta - alpha. Backward: theta -> theta + pi (beta is unchanged by it,
/// because the goal heading of the reversed robot is theta_ref + pi as well).
/// \param pose       Robot pose (x [m], y [m], theta [rad])
/// \param goal       Goal pose (x_ref [m], y_ref [m], theta_ref [rad])
/// \param direction  Driving direction the error is expressed for
PolarError polarError(const Pose2D& pose, const Pose2D& goal, DriveDirection direction);

/// The bearing alpha of the goal seen from the robot's forward heading [rad], in (-pi, pi];
/// the goal is ahead when |alpha| <= pi / 2.
double forwardBearing(const Pose2D& pose, const Pose2D& goal);

/// The linear law of SPEC §4.1 for the given driving direction:
/// v = +-k_rho rho, omega = k_alpha alpha + k_beta beta.
/// \param error      Polar error for that direction
/// \param direction  kBackward negates v (the error is already the reversed robot's)
/// \return Body twist (v [m/s], omega [rad/s]), not yet limited
Twist2D pointToPointLaw(const PolarError& error, DriveDirection direction,
                        const PointToPointGains& gains);

// ---------------------------------------------------------------------------------------------
// Point-to-point, nonlinear Lyapunov law, position only (SPEC §4.2)

/// Gains of the Lyapunov law v = k_v rho cos(alpha), omega = k_omega alpha + k_v cos sin.
struct LyapunovGains
{
  double k_v = 1.0;      ///< Speed gain [1/s], > 0
  double k_omega = 3.0;  ///< Bearing gain [1/s], > 0

  /// Throws std::invalid_argument naming the gain that is not > 0.
  void validate() const;
};

/// The Lyapunov law of SPEC §4.2. It drives backwards by itself when the goal is behind
/// (cos(alpha) < 0), so it needs no direction switching; beta is ignored.
/// \param error  Forward polar error (rho [m], alpha [rad])
/// \return Body twist (v [m/s], omega [rad/s]), not yet limited
Twist2D lyapunovLaw(const PolarError& error, const LyapunovGains& gains);

/// The Lyapunov function V = rho^2 / 2 + alpha^2 / 2 of SPEC §4.2 [m^2 + rad^2, mixed units as
/// in the note]; along the closed loop dV/dt = -k_v rho^2 cos^2(alpha) - k_omega alpha^2.
double lyapunovFunction(const PolarError& error);

// ---------------------------------------------------------------------------------------------
// Turning in place (before a trajectory, to a goal's heading)

/// How fast the robot turns in place: at full rate, braking just in time at a planned
/// deceleration, and never slower than a linear law.
struct TurnProfile
{
  double max_rate = 2.0;  ///< |omega| limit [rad/s], > 0
  /// Yaw deceleration the braking is planned for [rad/s^2], > 0; infinity: no braking curve
  double braking = 3.6;
  double gain = 3.0;  ///< The linear law omega = gain e under the braking curve [1/s], > 0
  /// The braking curve comes to rest this far before the target [rad], >= 0: where the caller
  /// stops the turn (or hands it to another law), so that it gets there at the linear law's
  /// slow rate and does not coast past.
  double stop_band = 0.015;
  /// The lag of the heading behind the command [s], >= 0: the braking starts on the error
  /// predicted this far ahead, as the wheels still turn at the previous rate for about that
  /// long (and the pose may be older than the command).
  double lag = 0.03;
};

/// The time-optimal turn in place under a rate and a deceleration limit, as a feedback law:
/// omega = sign(e) min(max_rate, max(gain |e|, sqrt(2 braking (|e_p| - stop_band)))), where the
/// predicted error e_p = e - previous_rate lag (0 once it would pass the target) and the root is
/// 0 inside the band. The linear law alone brakes along an exponential and spends most of a
/// large turn's time in its tail; here it only finishes the last stop_band.
/// \param heading_error  Heading still to turn, target - current, wrapped [rad]
/// \param previous_rate  The turn rate commanded in the previous cycle [rad/s]
/// \return omega [rad/s], the sign of heading_error (or 0)
double turnInPlaceRate(double heading_error, double previous_rate, const TurnProfile& profile);

// ---------------------------------------------------------------------------------------------
// Trajectory tracking with a reference robot (SPEC §4.3)

/// Gains of the reference-robot law; k4 weighs the lateral error.
struct TrackingGains
{
  double k1 = 2.0;   ///< Along-track gain [1/s], > 0
  double k3 = 4.0;   ///< Heading gain [1/s], > 0
  double k4 = 10.0;  ///< Lateral gain [1/m^2], > 0

  /// Throws std::invalid_argument naming the gain that is not > 0.
  void validate() const;
};

/// The reference robot's state at one instant: where it is and how it moves.
struct ReferenceState
{
  Pose2D pose;         ///< x_r [m], y_r [m], theta_r [rad]
  double v = 0.0;      ///< v_r, reference forward speed [m/s]
  double omega = 0.0;  ///< omega_r, reference yaw rate [rad/s]
};

/// Tracking error in the robot frame, e = Rot(z, theta) (X - X_r) (SPEC §4.3).
struct TrackingError
{
  double e1 = 0.0;  ///< Along the robot's heading: positive = robot ahead of the reference [m]
  double e2 = 0.0;  ///< Across, to the robot's left: positive = robot left of the reference [m]
  double e3 = 0.0;  ///< theta - theta_r, wrapped to (-pi, pi] [rad]
};

/// e = Rot(z, theta) (X - X_r), Rot = [[cos, sin, 0], [-sin, cos, 0], [0, 0, 1]].
/// \param pose       Robot pose (x [m], y [m], theta [rad])
/// \param reference  Reference pose (x_r [m], y_r [m], theta_r [rad])
TrackingError trackingError(const Pose2D& pose, const Pose2D& reference);

/// sin(x) / x, with its Taylor series near 0 where the quotient loses precision (and is 0/0 at 0).
double sinc(double x);

/// The reference-robot law of SPEC §4.3:
/// u1 = -k1 e1, u2 = -k4 v_r sinc(e3) e2 - k3 e3, v = u1 + v_r cos(e3), omega = u2 + omega_r.
/// \param error      Tracking error (e1 [m], e2 [m], e3 [rad])
/// \param reference  Reference speeds (v_r [m/s], omega_r [rad/s]); its pose is not used
/// \return Body twist (v [m/s], omega [rad/s]), not yet limited
Twist2D trackingLaw(const TrackingError& error, const ReferenceState& reference,
                    const TrackingGains& gains);

}  // namespace diff_drive_nav
