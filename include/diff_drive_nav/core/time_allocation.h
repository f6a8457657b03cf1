/// \file
/// Time allocation: the knot times of the spline through a plan's waypoints, chosen so that the
/// spline's actual speed, yaw rate and acceleration stay within the robot's limits (SPEC §3 only
/// bounds each segment's average speed, which a cubic overshoots between knots), and so that it
/// cruises at max_linear_speed wherever the limits allow.
///
/// Method:
///  1. A speed profile along the polyline gives the first durations: the speed at each inner
///     waypoint is capped where the spline has to turn (it rounds a corner of turn angle phi
///     over about the shorter neighbouring edge l: curvature 2 sin(phi / 2) / l, and there
///     v kappa <= max_angular_speed, v^2 kappa <= max_acceleration), a forward and a backward
///     pass limit the speed changes to kProfileAccelerationFraction of max_acceleration, and each
///     segment gets the shortest time of accelerating, cruising at kProfileSpeedFraction of
///     max_linear_speed and braking between its end speeds (never less than its length over
///     max_linear_speed). With waypoints every densifyWaypoints() spacing along long edges, a
///     straight plan of length L so takes about L / v_max + v_max / a_max.
///  2. Fit the spline and stretch every segment that breaks a limit, in rounds, until every
///     segment is within 1 + kStretchTolerance of its limits. The stretch a segment needs is its
///     worst ratio, requiredStretch() (speed and yaw rate scale as 1 / h, acceleration as
///     1 / h^2); its neighbours get the square root of it (through the C2 coupling a segment
///     often breaks a limit because of them), one round stretches by at most 1.3 (a segment
///     much slower than its neighbours bends the spline into a loop), and a segment that offends
///     again after two rounds slows its neighbourhood by its full ratio. O(n) with a small
///     constant: a round refits only windows of the spline around the stretched segments (a
///     change reaches ~0.27^k of itself k knots away) and steers by the ratios at 9 points per
///     segment; between rounds the whole spline is refitted and checked. The check is exact
///     without searching most segments: the velocity is a quadratic Bezier curve in local
///     time, in the triangles of its control points over 2 (then 8) pieces, which bound |v|
///     above and below and |omega_r| = |cross(v, a)| / |v|^2 above; only a segment whose bounds
///     straddle the tolerance gets the exact peaks of segmentPeaks(): the speed (|v|^2 is a
///     quartic: its maxima are at the ends or at the sign changes of its derivative), the
///     acceleration (affine in local time, so |a| peaks at an end) and the yaw rate (a quadratic
///     over a quartic: its extrema are at the ends or at the sign changes of a quintic), each
///     sign change isolated by the roots of the polynomial's derivatives and refined by
///     safeguarded Newton steps: no sampling, so no peak is missed. A segment the 9 points
///     missed is measured that way in the later rounds too.
///     When the result of steps 2 and 3 takes more than twice the speed profile's time, step 2
///     is tried again with wider escalated neighbourhoods (up to 4 and 8 segments either side)
///     and the fastest result kept: next to a sharp corner with knots close to it (a short
///     first edge, the corner check's splits) the narrow one kept slowing a growing
///     neighbourhood, and the plan crawled.
///  3. Scale all knot times by the largest remaining ratio if it exceeds 1. The rest-to-rest
///     spline through uniformly scaled times is the same curve slowed down uniformly (the
///     clamped spline is unique), so this last step enforces every limit exactly, whatever the
///     stretching left behind.
///  4. Step 3 alone applied to the lower bounds (times proportional to the segment lengths,
///     slowed down uniformly) is the simplest allocation that meets the limits; it is computed
///     too and the shorter of the two returned.
///  5. From rest: the knot times of the segments within two acceleration ramps
///     (max_linear_speed^2 / (2 max_acceleration)) of the start and the goal are tuned one at a
///     time, each lengthened or shortened in steps when that lowers the total after step 3's
///     exact scaling: steps 1-3 only stretch, and on the ramps they leave time below the limits,
///     which is most of a short plan. O(1) per plan (window refits) plus one global fit and
///     check, skipped when those segments hold under 5 % of the time (a long plan, where they
///     cannot gain much); the exact scaling keeps every limit, and the result is kept only when
///     faster.
/// A trajectory that starts moving (start_velocity, a replan from the reference's current
/// state) cannot be slowed down uniformly (its start slope is fixed in m/s): the result of step
/// 2 is returned when its exact peaks meet every limit, else the rest-to-rest trajectory.
/// Every step is O(n) in the number of waypoints, so the result meets the limits.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <functional>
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

/// Yaw-rate samples per segment of the former sampled peak search (kept for callers; the peak
/// search is exact now and does not sample).
constexpr std::size_t kYawRateSamples = 33;
/// Fractions of max_linear_speed and max_acceleration the speed profile of step 1 plans with:
/// the spline through the profile's knot times overshoots it slightly, which stretching would
/// otherwise have to take back.
constexpr double kProfileSpeedFraction = 1.0;
constexpr double kProfileAccelerationFraction = 0.9;
/// A start_velocity up to this fraction above max_linear_speed is accepted (the rounding of a
/// reference evaluated at its peak speed).
constexpr double kStartSpeedTolerance = 1e-6;
/// Default spacing of the waypoints densifyWaypoints() adds along long edges [m]: a few knots
/// per acceleration ramp at the default limits, so the spline can follow the speed profile.
constexpr double kDefaultKnotSpacing = 0.25;
/// Default knot-free length next to a corner for densifyWaypoints() [m].
constexpr double kDefaultCornerLength = 1.0;
/// Pieces densifyWaypoints() cuts the first piece after the plan's start and the last before
/// its goal into. From rest the spline's acceleration (linear between knots) has to rise to
/// max_acceleration and fall back to zero at max_linear_speed; with one segment for that whole
/// ramp (0.25 m at the default limits) a straight 1 m plan could not be timed below 1.07 x
/// L / v_max + v_max / a_max whatever its knot times (a search over them), with four 1.02.
constexpr std::size_t kRestEndPieces = 4;
/// A segment whose worst limit ratio is at most 1 + kStretchTolerance counts as within limits
/// while stretching (step 3); the final scaling (step 4) removes the rest exactly.
constexpr double kStretchTolerance = 0.01;
/// Stretch rounds before the final uniform scaling.
constexpr std::size_t kMaxStretchRounds = 100;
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

/// The waypoints with extra points on the straight edges (which the planner checked): every
/// stretch of an edge farther than corner_length from an inner waypoint is cut into equal
/// pieces no longer than max_spacing, with a point at each end of the stretch; the last piece
/// to the goal, and the first from the start when the trajectory starts from rest, are cut again
/// into kRestEndPieces, so the spline can ramp its acceleration up and down within the limits
/// (a replan from a moving reference keeps its first piece whole: a short first segment would
/// leave matchStartAcceleration() no room to match the reference). Extra knots along
/// a long edge let the spline accelerate, hold max_linear_speed and brake; none near a corner,
/// where the spline needs room to turn within the yaw-rate and acceleration limits (knots there
/// would pull it onto the sharp corner of the polyline).
/// \param max_spacing    Longest piece of the cut stretches [m], > 0
/// \param corner_length  Knot-free length next to an inner waypoint [m], >= 0
/// \param from_rest      Whether the trajectory starts at rest at the first waypoint
/// \throws std::invalid_argument when max_spacing or corner_length breaks its rule
std::vector<Eigen::Vector2d> densifyWaypoints(const std::vector<Eigen::Vector2d>& waypoints,
                                              double max_spacing,
                                              double corner_length = kDefaultCornerLength,
                                              bool from_rest = true);

/// The trajectory through the waypoints with the knot times of the method above, ending at rest.
/// \param waypoints       The plan's points, the first the reference's position [m]
/// \param final_heading   The goal's yaw [rad]
/// \param limits          Speed, yaw rate and acceleration limits (validated)
/// \param start_velocity  Velocity at the first waypoint [m/s] (0: from rest; else a replan
///                        from a moving reference, |start_velocity| <= max_linear_speed)
/// \throws std::invalid_argument on unusable waypoints, invalid limits or a start velocity that
///         is not finite or above max_linear_speed
SplineTrajectory fitTimedTrajectory(
    const std::vector<Eigen::Vector2d>& waypoints, double final_heading,
    const TrajectoryLimits& limits,
    const Eigen::Vector2d& start_velocity = Eigen::Vector2d::Zero());

/// A hand-over's start acceleration, matched as far as the limits allow (matchStartAcceleration).
struct StartAccelerationMatch
{
  /// The trajectory to start with: the input itself when nothing could be matched.
  SplineTrajectory trajectory;
  /// Share of the step from the input's own start acceleration to the reference's that the
  /// trajectory takes away, 1 - |remaining step| / |whole step|, in [0, 1]: 1 starts with the
  /// reference's acceleration exactly, 0 is the input (the whole step remains).
  double matched_share = 0.0;
  /// Factor by which the segments up to the free knot's were lengthened (>= 1) [-].
  double first_stretch = 1.0;
};

/// Shares of the acceleration step matchStartAcceleration() takes away, its component along
/// the start velocity and across it.
struct MatchedShares
{
  double along;   ///< [0, 1]
  double across;  ///< [0, 1]
};
/// The shares matchStartAcceleration() tries when the whole step cannot be taken away within
/// the limits, in the order of the step they leave (smallest first; ties in this order): the
/// curvature across the velocity before the speeding up along it, which at the speed limit
/// cannot continue, while the tracking feels a curvature step as a lateral error.
constexpr MatchedShares kMatchedShares[] = {{1.0, 1.0}, {0.75, 1.0},  {0.5, 1.0}, {0.25, 1.0},
                                            {0.0, 1.0}, {0.75, 0.75}, {0.5, 0.5}, {0.25, 0.25}};
/// Factors by which matchStartAcceleration() lengthens the segments up to the free knot's,
/// shortest first.
constexpr double kFirstSegmentStretches[] = {1.0, 1.15, 1.3, 1.6, 2.0};
/// Places of the free knot within the (lengthened) segment that holds it, as fractions of it.
/// Segments matchStartAcceleration() puts the free knot in: the first, then the next ones (a
/// first segment of a few centimetres leaves no room).
constexpr std::size_t kFreeKnotSegments = 3;
constexpr double kFreeKnotFractions[] = {0.5, 0.3, 0.7, 0.15, 0.85};

/// The hand-over with a matched acceleration. A clamped spline fixes the start slope only; its
/// start acceleration follows from the knots, so a replan from a moving reference would jump
/// from the old reference's acceleration to its own. One more knot inside the first segment,
/// its position left free, is the one extra condition per axis that also fixes the start
/// acceleration: the spline is affine in that knot's value, so two fits per axis give every
/// start acceleration exactly. The same waypoints, start velocity and end; the change decays by
/// ~0.27 per knot after the first segment.
/// Matching changes the first segments' curve; with the knot times the time allocation chose
/// for the velocity alone and the free knot in the middle of the first segment (the only
/// candidate before), it broke a limit in 18 % of the hand-overs along PRM plans
/// (bench_handover: mostly the speed or the acceleration within the first segment, by a few
/// per cent; a first segment of a few centimetres left no room). So candidates are tried in
/// order: the segments up to the free knot's lengthened by each of kFirstSegmentStretches
/// (shortest first, the later knot times shifted), the free knot at each of kFreeKnotFractions
/// of the first, then of each next of kFreeKnotSegments segments; the first whose exact peaks meet
/// every limit and that `acceptable` accepts (e.g. stays in free space) is returned. When no
/// candidate takes the whole step away, the one that leaves the smallest part of it
/// (kMatchedShares), so the acceleration still steps by less; with none, the input. \param
/// trajectory          A trajectory of at least one segment, within the limits \param
/// start_acceleration  The acceleration to start with [m/s^2], finite \param limits The limits
/// every returned trajectory meets exactly (validated) \param acceptable          An extra test a
/// candidate must pass (none when empty) 	hrows std::invalid_argument on an empty trajectory,
/// invalid limits or a start
///         acceleration that is not finite
StartAccelerationMatch matchStartAcceleration(
    const SplineTrajectory& trajectory, const Eigen::Vector2d& start_acceleration,
    const TrajectoryLimits& limits,
    const std::function<bool(const SplineTrajectory&)>& acceptable = {});

}  // namespace diff_drive_nav
