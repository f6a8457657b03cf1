/// \file
/// The corner check: a spline through a PRM path's corners bulges outwards, off the straight
/// edges the planner checked. The trajectory is sampled against the inflated map (obstacles
/// already grown by the robot radius, so the robot is a point there); wherever it leaves free
/// space while the plan itself is free there, the offending segment is split at the middle of
/// its straight edge (a point the planner already knows to be free) and the whole trajectory is
/// refitted and re-timed. Splitting pulls the spline towards the polyline, so the bulge shrinks
/// with each round; rounds repeat until the trajectory is collision-free, no offending segment
/// is long enough to split, or max_corner_rounds is reached.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "diff_drive_nav/core/occupancy_grid.h"
#include "diff_drive_nav/core/spline_trajectory.h"
#include "diff_drive_nav/core/time_allocation.h"

namespace diff_drive_nav
{
/// Cells above this value are not free (as in the planner's inflated map); unknown (-1) is not
/// free either.
constexpr std::int8_t kMaxFreeCellValue = 50;

/// How hard the corner check tries.
struct CornerCheckParams
{
  int max_corner_rounds = 10;      ///< Refit rounds at most, >= 1
  double min_split_length = 0.02;  ///< A segment shorter than this is not split again [m], > 0
  /// Exact clearance every sample keeps from the grid's obstacle cells (kOccupiedCell, the
  /// area outside the grid counts as one) on top of the cell values [m], >= 0; 0: the cell
  /// values alone. The node uses robot_radius + corner_clearance_margin: a cell of the
  /// planner's grid counts as free (<= kMaxFreeCellValue) when some point of it is admissible,
  /// so its points may lie up to a cell diagonal nearer the wall than robot_radius +
  /// safety_margin, inside the simulator's contact (robot_radius) at 0.05 m/cell.
  double clearance = 0.0;

  /// Throws std::invalid_argument naming the first parameter that breaks its rule.
  void validate() const;
};

/// True when (x, y) [m] lies on the grid in a cell whose value is in [0, kMaxFreeCellValue].
bool isFree(const OccupancyGrid& grid, const Eigen::Vector2d& point);

/// Distance from (x, y) [m] to the nearest obstacle cell's square (kOccupiedCell) or to the
/// outside of the grid [m], searched up to `reach` [m]: reach when nothing is nearer.
double obstacleDistance(const OccupancyGrid& grid, const Eigen::Vector2d& point, double reach);

/// isFree() and, when clearance > 0, obstacleDistance() >= clearance [m].
bool isClear(const OccupancyGrid& grid, const Eigen::Vector2d& point, double clearance);

/// Where a trajectory leaves free space although its plan does not.
struct Deviation
{
  std::size_t segment = 0;                          ///< Segment that holds the sample
  Eigen::Vector2d point = Eigen::Vector2d::Zero();  ///< The blocked sample [m]
};

/// Samples the trajectory every half cell of travel at max_linear_speed and returns, for each
/// segment, its first sample that is not clear (isClear) while the closest point of that
/// segment's straight edge (waypoint i to i + 1) is. Samples whose edge is blocked too are
/// the plan's own problem (e.g. a start inside the inflation) and are not reported.
/// \param trajectory        Trajectory through waypoints, knot i at waypoint i
/// \param waypoints         The points it was fitted through [m]
/// \param grid              The inflated map
/// \param max_linear_speed  Speed bound of the trajectory [m/s], > 0 (sets the sampling step)
/// \param clearance         As CornerCheckParams::clearance [m]
std::vector<Deviation> findDeviations(const SplineTrajectory& trajectory,
                                      const std::vector<Eigen::Vector2d>& waypoints,
                                      const OccupancyGrid& grid, double max_linear_speed,
                                      double clearance = 0.0);

/// The result of the corner check.
struct CollisionFreeFit
{
  SplineTrajectory trajectory;
  std::vector<Eigen::Vector2d> waypoints;  ///< The plan's waypoints plus the inserted ones [m]
  std::size_t inserted_waypoints = 0;      ///< How many the check added
  int rounds = 0;                          ///< Refits after the first fit
  /// Deviations left when the check gave up; empty when the trajectory is collision-free.
  std::vector<Deviation> remaining;
};

/// Timed trajectory through the waypoints (fitTimedTrajectory) that stays in the free space
/// of grid wherever the waypoints' straight edges do (the method in the file comment).
/// \param start_velocity  As for fitTimedTrajectory: 0 from rest, else a replan from a moving
///                        reference [m/s]
/// \throws std::invalid_argument on unusable waypoints or invalid limits or parameters
CollisionFreeFit fitCollisionFreeTrajectory(
    const std::vector<Eigen::Vector2d>& waypoints, double final_heading,
    const TrajectoryLimits& limits, const OccupancyGrid& grid, const CornerCheckParams& params,
    const Eigen::Vector2d& start_velocity = Eigen::Vector2d::Zero());

}  // namespace diff_drive_nav
