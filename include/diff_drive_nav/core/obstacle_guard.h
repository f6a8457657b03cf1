/// \file
/// Stopping for unplanned obstacles on a prescribed path (SPEC §5): which scan points block the
/// trajectory (the robot's disc swept along its next stretch), how far the reference may still
/// go, and a small state machine that turns that into a speed cap for the reference robot:
/// brake within the deceleration limit, wait, drive on when the way is free, and report a
/// blockage that lasts longer than the replan timeout. ROS-free.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "diff_drive_nav/core/motion_controller.h"
#include "diff_drive_nav/core/occupancy_grid.h"
#include "diff_drive_nav/core/types.h"  // Point2D

namespace diff_drive_nav
{
/// Distance needed to stop from `speed`: the latency at full speed, then constant deceleration,
/// speed * latency + speed^2 / (2 deceleration) [m].
/// \param speed         [m/s], >= 0
/// \param deceleration  [m/s^2], > 0
/// \param latency       Time before braking starts (sensing and control delays) [s], >= 0
double stoppingDistance(double speed, double deceleration, double latency);

/// The inverse of stoppingDistance: the highest speed that still stops within `distance` [m/s];
/// 0 for distance <= 0.
double speedToStopWithin(double distance, double deceleration, double latency);

/// The points of a laser scan in the map frame; beams without a return (non-finite, or outside
/// [range_min, range_max]) give none.
/// \param laser          Pose of the laser in the map frame [m, rad]
/// \param angle_min      Direction of the first beam in the laser frame [rad]
/// \param angle_increment  Between beams [rad]
/// \param ranges         [m]
std::vector<Point2D> scanPoints(const Pose2D& laser, double angle_min, double angle_increment,
                                const std::vector<float>& ranges, double range_min,
                                double range_max);

/// The points the static map does not explain: those with no wall cell (>= occupied_threshold)
/// within `tolerance` of them (discHitsObstacle). Without a map every point is kept.
/// \param tolerance  [m], >= 0: covers localisation error, range noise and the cell size
std::vector<Point2D> unexplainedPoints(const std::vector<Point2D>& points, const OccupancyGrid* map,
                                       std::int8_t occupied_threshold, double tolerance);

/// Marks the cell of each point as occupied (kOccupiedCell): the local obstacle layer over the
/// static map that the planner plans a detour on. Points off the grid are skipped.
void markPoints(const std::vector<Point2D>& points, OccupancyGrid& grid);

/// Length of path [m] the reference robot can still travel from clock t0 before a disc of
/// `radius` around it would contain one of the points; +inf when none does within `horizon` [m]
/// of path (or before the trajectory's end). The path is sampled every `time_step` [s] (> 0), the
/// first contact located between samples by bisection; each sample's stretch counts as straight.
/// A point already inside the disc at t0 blocks only where the disc comes closer to it (by more
/// than the range noise): a robot that touched an obstacle may always move away from it.
double freePathLength(const ReferenceTrajectory& trajectory, double t0, double horizon,
                      double radius, const std::vector<Point2D>& points, double time_step);

/// Parameters of the obstacle stop (config/controller.yaml, prefix obstacle_). Defaults equal
/// the YAML.
struct ObstacleGuardParams
{
  bool enabled = true;            ///< ~obstacle_check: false ignores /scan entirely
  double deceleration = 0.5;      ///< Braking for obstacles [m/s^2], > 0, <= the controller's
                                  ///< max_linear_acceleration (when that is on)
  double latency = 0.2;           ///< Scan period + control period + actuator lag [s], >= 0
  double stop_distance = 0.05;    ///< The reference stops this far before contact [m], >= 0
  double corridor_margin = 0.02;  ///< Added to robot_radius for unexplained points [m], >= 0
  double map_tolerance = 0.1;     ///< A point this near a /map wall is the wall [m], >= 0
  /// After a stop, the reference drives on only when the way is free for stop_distance plus
  /// this [m], > 0: range noise alone must not make it creep towards the obstacle.
  double resume_distance = 0.1;
  double replan_timeout = 5.0;          ///< Stopped this long: blocked (replanning) [s], > 0
  double scan_timeout = 0.5;            ///< A scan older than this stops the robot [s], > 0
  double sample_time = 0.02;            ///< Time step of the path sampling [s], > 0
  std::int8_t occupied_threshold = 65;  ///< /map cells >= this are walls (1..100)

  /// Path length to look ahead [m]: the stopping distance at `max_speed` plus the margins.
  double horizon(double max_speed) const;
  /// Throws std::invalid_argument naming the first parameter that breaks its rule.
  /// \param max_linear_acceleration  The controller's limit [m/s^2], 0 = off
  void validate(double max_linear_acceleration) const;
};

/// What the guard is doing.
enum class GuardState
{
  kClear,    ///< Nothing within the stopping distance: no speed cap
  kSlowing,  ///< An obstacle ahead: the reference brakes on the stopping curve
  kStopped,  ///< Stopped before the obstacle, waiting for it to go away
  kBlocked   ///< Stopped for longer than replan_timeout: a detour is needed
};

/// "clear", "slowing", "stopped" or "blocked".
std::string toString(GuardState state);

/// The state machine. The trajectory's clock runs at the speed cap it returns (time scaling
/// keeps the path and re-times it), so after a stop the same trajectory is resumed.
class ObstacleGuard
{
public:
  /// \throws std::invalid_argument when params.validate(max_linear_acceleration) does
  ObstacleGuard(const ObstacleGuardParams& params, double max_linear_acceleration);

  const ObstacleGuardParams& params() const { return params_; }

  /// One cycle.
  /// \param free_length  freePathLength ahead of the reference [m] (+inf: nothing)
  /// \param time         Absolute time [s], non-decreasing
  /// \return Speed cap for the reference robot [m/s] (+inf: none)
  double update(double free_length, double time);

  /// Back to kClear (a new task).
  void reset() { state_ = GuardState::kClear; }

  GuardState state() const { return state_; }
  /// Since when the robot waits (kStopped, kBlocked) [s].
  double stoppedSince() const { return stopped_since_; }

private:
  ObstacleGuardParams params_;
  GuardState state_ = GuardState::kClear;
  double stopped_since_ = 0.0;
};

}  // namespace diff_drive_nav
