/// \file
/// The timed reference trajectory of SPEC §3: a clamped cubic spline per axis through the
/// plan's waypoints, and the reference robot's speed, heading and yaw rate derived from it.
///
/// Hand-off (decided for the package): the trajectory starts at the plan's first waypoint (the
/// robot's position) at rest. When the robot's heading differs from the trajectory's start
/// heading (evaluate(0).heading), the controller first turns in place to it and then tracks
/// with the trajectory's clock shifted by the time the turn took. The spline is therefore not
/// bent to start tangent to the robot, which would make the path depend on the robot's heading.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "diff_drive_nav/core/cubic_spline.h"
#include "diff_drive_nav/core/types.h"

namespace diff_drive_nav
{
/// The reference robot's state at one time (SPEC §3).
struct TrajectoryPoint
{
  Eigen::Vector2d position = Eigen::Vector2d::Zero();      ///< (P_x, P_y) [m]
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();      ///< (x_dot, y_dot) [m/s]
  Eigen::Vector2d acceleration = Eigen::Vector2d::Zero();  ///< (x_ddot, y_ddot) [m/s^2]
  double linear_speed = 0.0;                               ///< v_r = |velocity| [m/s]
  double heading = 0.0;        ///< theta_r = atan2(y_dot, x_dot) [rad], in (-pi, pi]
  double angular_speed = 0.0;  ///< omega_r = (x_dot y_ddot - y_dot x_ddot) / v_r^2 [rad/s]

  /// The reference pose (x_r, y_r, theta_r) [m, m, rad].
  Pose2D pose() const { return {position.x(), position.y(), heading}; }
  /// The reference robot's twist (v_r [m/s], omega_r [rad/s]).
  Twist2D twist() const { return {linear_speed, angular_speed}; }
};

/// Below this speed [m/s] the reference robot counts as at rest: heading and yaw rate come from
/// the limits of the higher derivatives instead of 0/0. Large enough that the rounding error of
/// the velocity near a segment's end (~1e-16 of its coefficients) cannot swing omega_r.
constexpr double kRestSpeed = 1e-6;

/// A planar trajectory on its own clock: t = 0 at the first knot, t = duration() at the last.
/// Before t = 0 it is the start at rest, after duration() the end at rest. An empty trajectory
/// (default-constructed, no segment) tells the controller to stop.
class SplineTrajectory
{
public:
  SplineTrajectory() = default;

  /// \param x, y           One piecewise cubic per axis over the same knots, the first at 0 [s]
  /// \param final_heading  Heading to settle at after the end (the goal's yaw) [rad]
  /// \throws std::invalid_argument when the knots differ, the first is not 0 or a coefficient
  ///         or the heading is not finite
  SplineTrajectory(PiecewiseCubic x, PiecewiseCubic y, double final_heading);

  bool empty() const { return x_.empty(); }
  std::size_t segmentCount() const { return x_.segmentCount(); }
  /// Length of the trajectory in time [s]; 0 when empty.
  double duration() const { return empty() ? 0.0 : x_.endTime(); }
  /// t_0 = 0 < t_1 < ... < t_n [s]: the times the trajectory passes its waypoints.
  const std::vector<double>& knotTimes() const { return x_.knotTimes(); }
  const PiecewiseCubic& x() const { return x_; }          ///< P_x(t) [m]
  const PiecewiseCubic& y() const { return y_; }          ///< P_y(t) [m]
  double finalHeading() const { return final_heading_; }  ///< Goal yaw [rad]
  /// The waypoint the trajectory passes at knot i [m].
  Eigen::Vector2d waypoint(std::size_t i) const;

  /// The reference at time t [s] on the trajectory's clock, clamped: t < 0 gives the start at
  /// rest, t > duration() the end at rest. Where the speed is below kRestSpeed (the ends) the
  /// heading is the direction the robot is about to move in (leaving) or just moved in
  /// (arriving), taken from the first non-zero higher derivative, so it is defined everywhere;
  /// omega_r there is its limit cross(a, j) / (2 |a|^2).
  /// \pre !empty()
  TrajectoryPoint evaluate(double t) const;

  /// The reference in segment i at local time s in [0, t_{i+1} - t_i] [s], without the
  /// segment search of evaluate() (for loops over every segment).
  /// \pre i < segmentCount()
  TrajectoryPoint evaluateInSegment(std::size_t i, double s) const;

private:
  PiecewiseCubic x_;
  PiecewiseCubic y_;
  double final_heading_ = 0.0;
};

/// The trajectory that passes waypoint i at knot_times[i], starting and ending at rest
/// (SPEC §3 with v_xD0 = v_xDn = 0 on both axes).
/// \param knot_times     n + 1 strictly increasing times, the first 0 [s]
/// \param waypoints      n + 1 finite points [m]
/// \param final_heading  Goal yaw [rad]
/// \throws std::invalid_argument on mismatched sizes or non-finite or non-increasing input
SplineTrajectory fitRestToRestTrajectory(const std::vector<double>& knot_times,
                                         const std::vector<Eigen::Vector2d>& waypoints,
                                         double final_heading);

}  // namespace diff_drive_nav
