/// \file
/// Time allocation: the knot times of the rest-to-rest spline through a plan's waypoints, chosen
/// so that the spline's actual speed, yaw rate and acceleration stay within the robot's limits
/// (SPEC §3 only bounds each segment's average speed, which a cubic overshoots between knots).
///
/// Method:
///  1. Start every segment at its lower bound h_i = |P_{i+1} - P_i| / max_linear_speed (no
///     segment can be faster on average than the peak speed allows).
///  2. Fit the spline and measure each segment's peaks: the speed exactly (|v|^2 is a quartic
///     in local time; its maxima are at the ends or at the sign changes of v . a, found by
///     bisection between the roots of that cubic's derivative), the acceleration exactly (a is
///     affine in local time, so |a| peaks at an end), the yaw rate on kYawRateSamples samples with
///     each local maximum among them refined by golden-section search.
///  3. Stretch every segment that breaks a limit and go to 2, until every segment is within
///     1 + kStretchTolerance of its limits or after kMaxStretchRounds rounds. The stretch a
///     segment needs is its worst ratio, requiredStretch() (speed and yaw rate scale as 1 / h,
///     acceleration as 1 / h^2); it gets the square root of that, because through the C2
///     coupling a segment often breaks a limit because of its neighbours and the full ratio
///     overshoots (on random 25-point walks the total time came out ~20 % longer). Only the
///     segments near a stretched one are re-measured: the coupling decays by ~0.27 per knot.
///  4. Scale all knot times by the largest remaining ratio if it exceeds 1. The rest-to-rest
///     spline through uniformly scaled times is the same curve slowed down uniformly (the
///     clamped spline is unique), so this last step enforces the speed and acceleration limits
///     exactly and the yaw rate limit at its refined peaks, whatever the stretching left behind.
///  5. Step 4 alone applied to the lower bounds (times proportional to the segment lengths,
///     slowed down uniformly) is the simplest allocation that meets the limits; it is computed
///     too and the shorter of the two returned. Local stretching usually wins by 10-50 % (only
///     segments that break a limit are slowed), but not on every path.
/// Both candidates meet the limits, so the result does.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "diff_drive_nav/core/spline_trajectory.h"

namespace diff_drive_nav
{
/// The limits a trajectory must respect. Speeds default to config/robot.yaml's values.
struct TrajectoryLimits
{
  double max_linear_speed = 0.5;   ///< Peak |v_r| [m/s], > 0
  double max_angular_speed = 2.0;  ///< Peak |omega_r| [rad/s], > 0
  double max_acceleration = 0.5;   ///< Peak |(x_ddot, y_ddot)| [m/s^2], > 0

  /// Throws std::invalid_argument naming the first limit that is not a finite number > 0.
  void validate() const;
};

/// Largest values of one segment (or a whole trajectory).
struct MotionPeaks
{
  double linear_speed = 0.0;   ///< Peak |v_r| [m/s]
  double angular_speed = 0.0;  ///< Peak |omega_r| [rad/s]
  double acceleration = 0.0;   ///< Peak |(x_ddot, y_ddot)| [m/s^2]
};

/// Yaw-rate samples per segment (both ends included) in the peak search, before refinement.
constexpr std::size_t kYawRateSamples = 33;
/// A segment whose worst limit ratio is at most 1 + kStretchTolerance counts as within limits
/// while stretching (step 3); the final scaling (step 4) removes the rest exactly.
constexpr double kStretchTolerance = 0.01;
/// Stretch rounds before the final uniform scaling.
constexpr std::size_t kMaxStretchRounds = 50;
/// Consecutive waypoints closer than this [m] are rejected: a zero-length segment has no
/// direction and would need zero time.
constexpr double kMinWaypointSpacing = 1e-6;

/// The peaks of segment i of a trajectory (see the file comment for how each is found).
MotionPeaks segmentPeaks(const SplineTrajectory& trajectory, std::size_t i);

/// The peaks over every segment of a trajectory; all zero for an empty one.
MotionPeaks trajectoryPeaks(const SplineTrajectory& trajectory);

/// The factor by which a segment's (or a trajectory's) duration must grow to meet the worst
/// limit: speed and yaw rate scale as 1 / h, acceleration as 1 / h^2, hence
/// max(v / v_max, omega / omega_max, sqrt(a / a_max)); <= 1 when every limit is met.
double requiredStretch(const MotionPeaks& peaks, const TrajectoryLimits& limits);

/// Throws std::invalid_argument naming the waypoint when there are fewer than two, one is not
/// finite, or two consecutive ones are closer than kMinWaypointSpacing.
void requireUsableWaypoints(const std::vector<Eigen::Vector2d>& waypoints);

/// The rest-to-rest trajectory through the waypoints with the knot times of the method above.
/// \param waypoints      The plan's points, the first the robot's position [m]
/// \param final_heading  The goal's yaw [rad]
/// \param limits         Speed, yaw rate and acceleration limits (validated)
/// \throws std::invalid_argument on unusable waypoints or invalid limits
SplineTrajectory fitTimedTrajectory(const std::vector<Eigen::Vector2d>& waypoints,
                                    double final_heading, const TrajectoryLimits& limits);

}  // namespace diff_drive_nav
