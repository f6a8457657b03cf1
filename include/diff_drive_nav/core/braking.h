/// \file
/// Braking along the trajectory in force. A plan that cannot be handed over from the moving
/// reference (it turns back, or no trajectory from the moving state stays in free space) used to
/// start from rest at the plan's first point: the robot, still moving, then braked off any
/// trajectory, in its old direction, on a path neither the corner check nor the controller's
/// obstacle stop looked at (a corner touched in exploration.test). Instead the reference brakes
/// to rest along the path it already follows (a trajectory the stop watches, checked against the
/// current map), and the new trajectory starts from rest where it stops.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "diff_drive_nav/core/occupancy_grid.h"
#include "diff_drive_nav/core/spline_trajectory.h"

namespace diff_drive_nav
{
/// The reference of `trajectory` from its time `clock` on, braked to rest along the same path:
/// B(t) = P(clock + s(t)) with s(t) = rate (t - t^2 / (2 T)) and T = v0 / deceleration, where
/// v0 = rate v(clock) is the reference's speed: its clock runs at `rate` trajectory seconds per
/// second (the controller's obstacle check slows it), so the path parameter slows linearly from
/// rate to 0 at T (on a stretch the trajectory cruises, the speed falls linearly from v0 to 0).
/// When the trajectory ends before clock + rate T / 2, B is its own rest at that rate (it ends at
/// rest there). Fitted per axis as a clamped cubic spline through B every sample_period or less,
/// its start slope the reference's velocity (rate times the trajectory's), its end slope 0; its
/// final heading is the arriving one.
/// \param trajectory     The trajectory in force, not empty
/// \param clock          Time on it where the braking starts [s], in [0, duration)
/// \param rate           The rate its clock runs at there, in (0, 1] (1: its own timing)
/// \param deceleration   Rate the speed falls at [m/s^2], > 0
/// \param sample_period  Longest time between the fitted samples [s], > 0
/// \return Empty when the reference is at rest at clock already (speed below kRestSpeed, or
///         clock at the end)
/// \throws std::invalid_argument on an empty trajectory, a clock outside it, a rate outside
///         (0, 1] or a non-positive deceleration or sample period
SplineTrajectory brakeAlong(const SplineTrajectory& trajectory, double clock, double rate,
                            double deceleration, double sample_period);

/// The first point of the trajectory, sampled every half cell of travel at max_linear_speed,
/// that is not clear (isClear of core/corner_check.h with the given clearance); none when every
/// sample is.
/// \throws std::invalid_argument when max_linear_speed is not positive
std::optional<Eigen::Vector2d> firstBlockedPoint(const SplineTrajectory& trajectory,
                                                 const OccupancyGrid& grid, double max_linear_speed,
                                                 double clearance);

/// True when every point of the straight segment from `from` to `to` [m], sampled every half
/// cell, is clear (isClear with the given clearance [m]).
bool isSegmentClear(const OccupancyGrid& grid, const Eigen::Vector2d& from,
                    const Eigen::Vector2d& to, double clearance);

/// The waypoints of the plan from rest at `rest`, where the braking stopped: `rest`, then the
/// farthest point along the plan's polyline that a straight segment from `rest` reaches clear
/// (isSegmentClear), then the plan's points after it. The braking overran the plan's first point
/// (where the planner started, behind the rest point): going back to it and turning there makes
/// the spline loop round that point at a crawl (a plan from rest of 2.55 m was timed at 47 s, one
/// of 19.6 m at 9296 s), while the robot can turn in place at rest towards any point it sees.
/// The farthest visible vertex is taken, then the farthest clear point of the edge after it (a
/// bisection: any clear point is a valid shortcut). When nothing past the plan's first point is
/// reached, the plan as it is after `rest`.
/// \param plan       The plan's waypoints [m], at least 2, the first one where it started
/// \param clearance  As for isSegmentClear [m]
/// \return At least 2 points; the last one is the plan's last
/// \throws std::invalid_argument when the plan has fewer than 2 points
std::vector<Eigen::Vector2d> shortcutFromRest(const OccupancyGrid& grid,
                                              const Eigen::Vector2d& rest,
                                              const std::vector<Eigen::Vector2d>& plan,
                                              double clearance);

}  // namespace diff_drive_nav
