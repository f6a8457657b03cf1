/// \file
/// The trajectory_generator node (CONTRACT.md): /plan (nav_msgs/Path) and the planner's
/// inflated map in; /trajectory (the timed C2 spline, exact) and ~path (nav_msgs/Path sampled
/// for rviz) out. The maths is in core/time_allocation.h and core/corner_check.h; this class
/// reads parameters, converts the plan and publishes.
#pragma once

#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Path.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <ros/spinner.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <Eigen/Core>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "diff_drive_nav/ControllerState.h"
#include "diff_drive_nav/core/corner_check.h"
#include "diff_drive_nav/core/occupancy_grid.h"
#include "diff_drive_nav/core/spline_trajectory.h"
#include "diff_drive_nav/core/time_allocation.h"
#include "diff_drive_nav/core/trajectory_generator_params.h"

namespace diff_drive_nav
{
class TrajectoryGeneratorNode
{
public:
  /// \throws std::invalid_argument on an invalid parameter
  TrajectoryGeneratorNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh);

private:
  void onPlan(const nav_msgs::Path& plan);
  /// On its own thread (state_spinner_): a plan whose corner check or transform keeps onPlan
  /// busy for seconds still decides on the controller's state of that moment. Served with the
  /// other callbacks, the state was as old as the plan's work when the braking was decided:
  /// past kMaxBrakingStateAge, the moving robot was handed a trajectory from rest where it had
  /// been 1.4 m before, and drove back into a wall.
  void onControllerState(const ControllerState& state);
  /// A copy of the latest ~state (none yet: nullopt), taken under state_mutex_.
  std::optional<ControllerState> latestControllerState() const;
  /// Where the reference of the trajectory in force will be at a hand-over time.
  struct Handover
  {
    ros::Time time;         ///< now + handover_lead
    double clock = 0.0;     ///< On the trajectory in force at `time` [s]
    double rate = 1.0;      ///< Trajectory seconds per second its clock runs at, in [0, 1]
    TrajectoryPoint point;  ///< The trajectory's own state at `clock` (its own timing)
  };
  /// The hand-over state, extrapolated from the controller's ~state (at most max_state_age old
  /// [s]) at the rate the clock runs there; none when there is no moving reference to hand over
  /// from (none tracked, one at rest: the obstacle check holds it, or one at an end).
  std::optional<Handover> handoverState(const ros::Time& now, double max_state_age) const;
  void onInflatedMap(const nav_msgs::OccupancyGrid& map);

  /// Why a plan from rest at `start` (map_frame) cannot be the robot's: it stands more than
  /// kMaxFromRestGap away (tf map_frame -> robot_frame, the latest); empty when it stands
  /// there, or when its pose is not known.
  std::string robotElsewhereError(const Eigen::Vector2d& start) const;
  /// The plan's positions in map_frame and the goal's yaw there.
  /// \throws std::invalid_argument when a pose is not finite or the plan's frame has no
  ///         transform to map_frame
  std::vector<Eigen::Vector2d> waypointsInMapFrame(const nav_msgs::Path& plan,
                                                   double& final_heading);
  /// The timed trajectory, corner-checked when the inflated map is known.
  /// \param clean  When given: set to false (and no warning logged) if the corner check left
  ///               the trajectory outside free space somewhere
  SplineTrajectory generate(const std::vector<Eigen::Vector2d>& waypoints, double final_heading,
                            const Eigen::Vector2d& start_velocity, bool* clean);
  /// The hand-over trajectory that also starts with the reference's acceleration [m/s^2]
  /// (matchStartAcceleration), within the limits and in free space: as much of the
  /// acceleration step as a candidate can take away; the trajectory unchanged when none can.
  SplineTrajectory withMatchedAcceleration(const SplineTrajectory& trajectory,
                                           const Eigen::Vector2d& acceleration);
  /// Publishes /trajectory and ~path; ~path starts with the poses of the trajectory in force up
  /// to a hand-over's start_time (from `from`), so it shows where the robot will go.
  void publish(const SplineTrajectory& trajectory, const ros::Time& start_time,
               const ros::Time& from);
  /// A plan the moving reference cannot be handed over to: the reference brakes to rest along
  /// the trajectory in force (core/braking.h), published now, and the plan's trajectory from
  /// rest where it stops follows (deferred_) once the controller tracks the braking.
  /// \param from  Where the braking starts (handoverState)
  /// \return False when there is nothing to brake (the caller starts the plan from rest)
  bool brakeThenPlan(const std::vector<Eigen::Vector2d>& waypoints, double final_heading,
                     const Handover& from, const ros::Time& now);
  /// Publishes the deferred trajectory once the braking's end is near and the controller
  /// tracks the braking (or the braking has ended); checked every kDeferredCheckPeriod by
  /// deferred_timer_ while one waits.
  void publishDeferred(const ros::Time& now);

  TrajectoryGeneratorParams params_;
  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  std::optional<OccupancyGrid> inflated_map_;
  bool warned_without_map_ = false;
  SplineTrajectory last_trajectory_;  ///< The trajectory in force (empty: none)
  ros::Time last_start_;              ///< Its start_time
  /// When this node subscribed to /plan: an older plan is a replay (predatesError)
  ros::Time started_;
  mutable std::mutex state_mutex_;
  std::optional<ControllerState> controller_state_;  ///< The latest ~state (state_mutex_)
  /// The trajectory from rest that follows a braking one (brakeThenPlan).
  struct Deferred
  {
    SplineTrajectory trajectory;
    ros::Time start_time;          ///< The braking's end
    ros::Time braking_start_time;  ///< The braking's own start_time (on /trajectory)
  };
  std::optional<Deferred> deferred_;
  ros::NodeHandle nh_;
  ros::Timer deferred_timer_;
  ros::CallbackQueue state_queue_;  ///< Before state_subscriber_, which removes its callbacks
  ros::Subscriber state_subscriber_;
  ros::Subscriber plan_subscriber_;
  ros::Subscriber map_subscriber_;
  ros::Publisher trajectory_publisher_;
  ros::Publisher path_publisher_;
  /// Last: stopped first, before the members its callback touches are destroyed.
  std::unique_ptr<ros::AsyncSpinner> state_spinner_;
};

}  // namespace diff_drive_nav
