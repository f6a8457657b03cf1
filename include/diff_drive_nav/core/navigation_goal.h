/// \file
/// ROS-free parts of the move_base server: goal validation with move_base's rules,
/// the server's parameters, the bounded obstacle recovery, the waypoint counter and the progress
/// along a timed trajectory.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "diff_drive_nav/core/motion_controller.h"
#include "diff_drive_nav/core/types.h"

namespace diff_drive_nav
{
/// A quaternion (x, y, z, w), as geometry_msgs/Quaternion.
struct Quaternion
{
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
  double w = 1.0;
};

/// Empty when the quaternion may orient a navigation goal, else why not; the rules of
/// move_base's isQuaternionValid: no NaN or infinity, squared length >= 1e-6, and once
/// normalised its rotation keeps the vertical axis within 1e-3 (|z-axis . rotated z-axis - 1|).
std::string quaternionProblem(const Quaternion& q);

/// The yaw of a quaternion that passed quaternionProblem, normalised first [rad].
double yawOfValidQuaternion(const Quaternion& q);

/// Empty when a goal's position is finite, else why not.
std::string positionProblem(double x, double y, double z);

/// The move_base server's parameters (config/move_base.yaml; the same defaults).
struct NavigationServerParams
{
  std::string global_frame = "map";       ///< ~global_frame: the planner's and controller's
  std::string robot_frame = "base_link";  ///< ~robot_frame
  double feedback_rate = 10.0;            ///< ~feedback_rate: feedback and progress [Hz], >= 5
  double transform_timeout = 0.5;         ///< ~transform_timeout: wait for a goal's tf [s], > 0
  /// ~plan_timeout: the longest the planner may take for one plan (a failing query grows the
  /// roadmap to max_samples first) [s], > 0.
  double plan_timeout = 60.0;
  /// ~controller_timeout: the controller must take the trajectory, and keep publishing ~state
  /// while it drives, within this [s], > 0; else the goal aborts (controller fault).
  double controller_timeout = 5.0;
  double pose_timeout = 3.0;  ///< ~pose_timeout: the controller without a pose this long [s], > 0
  /// ~max_blocked_time: stopped for obstacles this long in all (summed over the stops of one
  /// goal): recovery (clear the marked obstacles, replan) once; the next time: abort [s], > 0.
  double max_blocked_time = 20.0;
  /// ~brake_timeout: a cancelled goal waits this long for the controller to report rest [s] > 0.
  double brake_timeout = 5.0;
  /// ~waypoint_tolerance: an intermediate waypoint counts as passed within this [m], > 0.
  double waypoint_tolerance = 0.25;
  /// ~replan_on_map_update: on each new inflated map of the planner (a growing map
  /// in mapping mode), the rest of the trajectory driven is checked against it, and the goal
  /// is replanned when the map blocks it (core/exploration.h, findPathBlockage).
  bool replan_on_map_update = true;

  /// Throws std::invalid_argument naming the first parameter that breaks its rule.
  void validate() const;
};

/// The bounded recovery of one goal. The time the robot stands stopped for obstacles is summed
/// over the goal's stops; once it exceeds max_blocked_time, the first time recover() is true
/// (clear and replan), the second time giveUp() is true (abort). Never a third option.
class BlockageBudget
{
public:
  explicit BlockageBudget(double max_blocked_time) : max_blocked_time_(max_blocked_time) {}

  /// One observation: stopped (the controller's obstacle state stopped or blocked) at time [s].
  void update(bool stopped, double time);
  /// Stopped time counted since the goal started (or since the recovery) [s].
  double blockedTime(double time) const;
  /// True once when the budget is spent the first time; starts the second budget.
  bool recover(double time);
  /// The recovery now, whatever the time stopped (a detour found no path): true unless it was
  /// used already; starts the second budget.
  bool recoverNow(double time);
  /// True when the budget is spent after the recovery.
  bool giveUp(double time) const;
  bool recovered() const { return recovered_; }

private:
  double max_blocked_time_;
  double accumulated_ = 0.0;
  bool stopped_ = false;
  double stopped_since_ = 0.0;
  bool recovered_ = false;
};

/// Whether a periodic sender (the controller's ~state) has fallen silent, on two clocks. On a
/// simulated clock the silence is measured in simulated time, but the receiver is not part of
/// the simulator's lockstep: while it (or its sender) is not scheduled on a loaded machine, the
/// clock runs on at real_time_factor, and at 10 half a second of wall time is 5 s of simulated
/// silence from a sender that is alive. So a sender counts as silent only once it has been
/// quiet for the timeout on both clocks: simulated time (what the robot lives by) and wall time
/// (what a live process needs to be heard). On a wall clock both are the same, and on a
/// simulated clock slower than the wall clock the simulated time decides.
class SilenceWatch
{
public:
  /// A message was received at sim_time [s] and wall_time [s] (any origin, always the same).
  void heard(double sim_time, double wall_time)
  {
    sim_heard_ = sim_time;
    wall_heard_ = wall_time;
  }
  /// True when nothing was heard for more than timeout [s] on both clocks.
  bool silentFor(double timeout, double sim_now, double wall_now) const
  {
    return sim_now - sim_heard_ > timeout && wall_now - wall_heard_ > timeout;
  }
  /// The silence in simulated time [s].
  double simSilence(double sim_now) const { return sim_now - sim_heard_; }

private:
  double sim_heard_ = 0.0;
  double wall_heard_ = 0.0;
};

/// Counts the intermediate waypoints passed: waypoint i (i < last) is passed when the robot
/// comes within tolerance of it, in order; the last one only by the controller's "reached".
class WaypointCounter
{
public:
  WaypointCounter(std::vector<Pose2D> waypoints, double tolerance);
  /// Updates with the robot's position; returns the number of waypoints passed.
  std::size_t update(double x, double y);
  std::size_t passed() const { return passed_; }
  /// All intermediate ones passed and the last one reached.
  void reachedAll() { passed_ = waypoints_.size(); }
  /// Index of the waypoint driven to (the last one when all intermediate ones are passed).
  std::size_t current() const;

private:
  std::vector<Pose2D> waypoints_;
  double tolerance_;
  std::size_t passed_ = 0;
};

/// Remaining length and time along a timed reference trajectory, tabulated once so that each
/// control cycle only interpolates.
class TrajectoryProgress
{
public:
  TrajectoryProgress() = default;
  /// \param step  Tabulation step in trajectory time [s], > 0
  explicit TrajectoryProgress(const ReferenceTrajectory& trajectory, double step = 0.05);

  /// Path length from trajectory time t to the end [m], >= 0 (t clamped to the trajectory).
  double remainingDistance(double t) const;
  /// duration - t, >= 0 [s].
  double remainingTime(double t) const;
  double length() const { return lengths_.empty() ? 0.0 : lengths_.back(); }

private:
  double step_ = 0.05;
  double duration_ = 0.0;
  std::vector<double> lengths_;  ///< Path length from 0 to k step (the last entry: duration)
};

}  // namespace diff_drive_nav
