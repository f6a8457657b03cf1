/// \file
/// The controller's sequencing around the control laws of control_laws.h: which law is in
/// charge, backward driving with hysteresis, the turn in place before tracking, the hand-off
/// from tracking to point-to-point at the end of a trajectory, and a goal-reached latch that
/// neither oscillates nor creeps. ROS-free: the node feeds it poses and times and sends what it
/// returns.
#pragma once

#include <algorithm>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "diff_drive_nav/core/control_laws.h"
#include "diff_drive_nav/core/twist_limiter.h"
#include "diff_drive_nav/core/types.h"

namespace diff_drive_nav
{
/// The control law chosen by the user (CONTRACT.md: ~mode).
enum class ControlMode
{
  kTracking,      ///< Reference-robot tracking of /trajectory (SPEC §4.3)
  kPointToPoint,  ///< Linear (rho, alpha, beta) law to a goal pose (SPEC §4.1)
  kLyapunov       ///< Nonlinear position law (SPEC §4.2), then a turn in place to the goal yaw
};

/// "tracking", "point_to_point" or "lyapunov".
std::string toString(ControlMode mode);

/// The inverse of toString(ControlMode).
/// \throws std::invalid_argument naming the parameter mode and the accepted names
ControlMode parseControlMode(const std::string& name);

/// What the controller is doing right now.
enum class ControlPhase
{
  kIdle,         ///< No task: zero command
  kTurnToStart,  ///< Turning in place to the trajectory's start heading; its clock waits
  kTracking,     ///< Following the reference robot
  kApproach,     ///< Driving to a point goal (or the trajectory's end, after the hand-off)
  kAlign,        ///< At the goal position, turning in place to the goal heading, then waiting
                 ///< (zero command) for the robot to come to rest inside the tolerances
  kReached       ///< Goal reached at rest: zero command until the next task
};

/// "idle", "turn_to_start", "tracking", "approach", "align" or "reached".
std::string toString(ControlPhase phase);

/// A reference trajectory for the tracking law: the reference robot's state as a function of
/// time since the trajectory's start. The spline of /trajectory implements it in the node; the
/// tests use analytic curves.
class ReferenceTrajectory
{
public:
  virtual ~ReferenceTrajectory() = default;

  /// Length of the trajectory in time [s], >= 0.
  virtual double duration() const = 0;

  /// The reference robot at time t since the start [s], t in [0, duration()]; the heading must
  /// be defined also where the reference is at rest (its ends).
  virtual ReferenceState at(double t) const = 0;
};

/// Everything the controller needs besides the pose. Defaults equal config/controller.yaml.
struct ControllerParams
{
  ControlMode mode = ControlMode::kTracking;  ///< Law for the next task
  PointToPointGains point_to_point;           ///< SPEC §4.1 gains
  LyapunovGains lyapunov;                     ///< SPEC §4.2 gains
  TrackingGains tracking;                     ///< SPEC §4.3 gains
  TwistLimits limits;                         ///< Output limits

  /// Goal position tolerance [m], > 0. The controller aims at half of it (then turns in place)
  /// and drives again only when pushed outside it.
  double xy_tolerance = 0.02;
  /// Goal heading tolerance [rad], > 0. The final turn stops at half of it, so the robot comes
  /// to rest inside it; the goal counts as reached only once the measured pose is at rest
  /// inside both tolerances (else the turn starts again).
  double yaw_tolerance = 0.03;
  /// Half width of the band around |alpha| = pi/2 in which the driving direction is kept
  /// (no chattering between forward and backward) [rad], in [0, pi/2).
  double reverse_hysteresis = 0.2;
  /// A trajectory whose start heading differs from the robot's by more than this is preceded
  /// by a turn in place [rad], in (0, pi].
  double start_turn_threshold = 0.5;
  /// Intermediate waypoints (point modes following a trajectory's knots) count as passed
  /// within this distance [m], > 0.
  double waypoint_tolerance = 0.1;

  /// Throws std::invalid_argument naming the first parameter (or gain condition) that is broken.
  void validate() const;
};

/// The controller node's own settings besides ControllerParams (config/controller.yaml).
struct ControllerNodeParams
{
  double rate = 50.0;  ///< Control rate [Hz], > 0
  /// A pose whose map -> odom or odom -> base_link is older than this stops the robot [s], > 0
  double pose_timeout = 0.5;
  /// The ticks fall at k / rate + tick_offset of ROS time [s], in [0, 1 / rate): 5 ms puts them
  /// between the motor driver's (100 Hz, on multiples of 10 ms), so that on the simulated clock
  /// each tick sees the driver's last odometry and its command reaches the driver's next tick,
  /// in the same order in every run (ros/grid_timer.h).
  double tick_offset = 0.005;
  /// A /trajectory whose start_time is further than this from now (or unset), or not newer
  /// than the last one accepted, is refused: a latched one replayed after a restart never moves
  /// the robot again (core/message_age.h) [s], > 0
  double max_trajectory_age = 1.0;
  std::string map_frame = "map";         ///< Frame of goals, trajectories and the pose
  std::string odom_frame = "odom";       ///< Between the two: the odometry's frame (REP 105)
  std::string base_frame = "base_link";  ///< The robot's frame

  /// Throws std::invalid_argument naming the first parameter that breaks its rule.
  void validate() const;
};

/// One control cycle's result: the command and what it was computed from (for ~state).
struct ControllerOutput
{
  Twist2D command;  ///< The limited command to send [m/s, rad/s]
  ControlPhase phase = ControlPhase::kIdle;
  DriveDirection direction = DriveDirection::kForward;  ///< Of the point-to-point law
  PolarError polar;           ///< (rho, alpha, beta) to the current point goal
  TrackingError tracking;     ///< (e1, e2, e3) to the reference robot
  ReferenceState reference;   ///< Reference robot (tracking phases)
  bool goal_reached = false;  ///< The last task's goal is reached
};

/// The controller's state machine. Not thread-safe: call it from one thread.
class MotionController
{
public:
  /// \throws std::invalid_argument when params.validate() does
  explicit MotionController(const ControllerParams& params);

  const ControllerParams& params() const { return params_; }
  /// Replaces the parameters (live tuning); the task in progress goes on with them.
  /// \throws std::invalid_argument when params.validate() does; nothing changes then
  void setParams(const ControllerParams& params);

  /// Chooses the law for the next task (the running one keeps its law).
  void setMode(ControlMode mode) { params_.mode = mode; }

  /// Drives to a goal pose (x [m], y [m], theta [rad]). Tracking mode has no reference here and
  /// uses the point-to-point law.
  void setGoal(const Pose2D& goal);

  /// Drives through waypoints to the last one, whose heading is the goal heading; the
  /// intermediate ones are passed within waypoint_tolerance. Empty = stop().
  void setWaypoints(const std::vector<Pose2D>& waypoints);

  /// Tracks a trajectory (tracking mode), then settles at its end with the point-to-point law.
  /// Its clock starts at start_time, or at the first update() after this call when that is
  /// later; a turn in place before the start delays it by the time the turn takes.
  /// A hand-over: while another trajectory is being tracked (phase tracking), the new one waits
  /// until start_time and then takes over. One that starts moving takes over with its clock at
  /// time - start_time, without a turn in place: the generator fitted it from the reference's
  /// state at start_time on the old one, so the reference moves on continuously. One that
  /// starts at rest starts as any other.
  /// \param start_time     Absolute time of the trajectory's t = 0 [s]
  /// \param final_heading  Heading to settle at the end [rad]
  void setTrajectory(std::shared_ptr<const ReferenceTrajectory> trajectory, double start_time,
                     double final_heading);

  /// Cancels the task: zero command from now on.
  void stop();

  /// Caps the reference robot's speed along the trajectory (tracking phase): its clock is slowed
  /// (time scaling), so it keeps to the same path, re-timed, and may stop and go on. A lower cap
  /// is followed at up to max_linear_acceleration (the caller's cap is a gentler braking curve);
  /// a higher one is approached with the given acceleration. A new trajectory starts uncapped,
  /// except one handed over from the moving reference: the cap and the reference's speed carry
  /// over to it.
  /// \param max_speed     [m/s], >= 0; +inf = no cap
  /// \param acceleration  Ramp back up to the trajectory's own speed [m/s^2], > 0
  void setReferenceSpeedCap(double max_speed, double acceleration);

  /// The trajectory being tracked (phases turn_to_start and tracking), or nullptr.
  const ReferenceTrajectory* trackedTrajectory() const;
  /// The trajectory clock of the last update [s] (time along the trajectory, not wall time).
  double trajectoryClock() const { return trajectory_clock_; }
  /// Trajectory seconds per second the clock ran at in the last cycle, in [0, 1].
  double trajectoryClockRate() const { return clock_rate_; }
  /// The start_time of the trajectory being tracked [s] (as given to setTrajectory()).
  double trajectoryStart() const { return trajectory_start_; }

  /// A cycle without a pose, in which the caller sends zero instead of update(): the reference
  /// robot waits where it is (its clock stands still, a hand-over waiting with it), and when
  /// the pose returns the reference and the command both ramp up from rest. Without the hold
  /// the reference would run on while the robot stands, and the robot would then chase it,
  /// cutting the corners it was meant to drive round.
  /// \param time  Absolute time of the cycle [s], non-decreasing between calls
  void holdWithoutPose(double time);
  /// The control period the caller means to keep [s], > 0; 0 (the default) = none. A cycle that
  /// comes later than twice this (a loaded machine) changes the command by no more than the
  /// acceleration limits allow in two periods: the robot, which kept the last command while the
  /// cycles were missed, is not asked for a step it would follow at the motors' full torque.
  void setControlPeriod(double period) { control_period_ = std::max(0.0, period); }

  /// One control cycle.
  /// \param pose  Measured pose in the goal's frame (x [m], y [m], theta [rad])
  /// \param time  Absolute time [s], non-decreasing between calls
  ControllerOutput update(const Pose2D& pose, double time) { return update(pose, time, time); }

  /// One control cycle with the time the pose was measured at (its stamp) [s]: whether the
  /// robot is at rest at the goal is judged over the poses' own stamps, so a pose that stops
  /// updating (a late estimate) does not pass for a robot at rest.
  ControllerOutput update(const Pose2D& pose, double time, double pose_time);

  /// How long the measured pose must hold still (by its stamps) at the goal before the goal
  /// counts as reached [s]: the wheels' loops (time constant ~0.05 s) have spun down by then.
  static constexpr double kSettleTime = 0.25;
  /// "Still": the pose stays within this distance [m] and angle [rad] of where the wait began
  /// (over kSettleTime: below 4 mm/s and 0.008 rad/s on average).
  static constexpr double kSettleDistance = 1e-3;
  static constexpr double kSettleYaw = 2e-3;
  /// After this long of zero command (by the poses' stamps) the robot counts as at rest even if
  /// its pose never held still that well (the jitter of a localizer's corrections) [s]: the
  /// wheels have long stopped.
  static constexpr double kMaxSettleTime = 1.0;

private:
  void startApproach(const Pose2D& pose);
  Twist2D trackingStep(const Pose2D& pose, double time, ControllerOutput& output);
  Twist2D approachStep(const Pose2D& pose, ControllerOutput& output);
  /// The last distance to a trajectory's end, driven straight along the robot's heading (the
  /// end lies on that line, to within the lateral error): no bearing to a point centimetres
  /// away, which turns the robot by whatever millimetres it is off the line, and no final
  /// heading to curve towards, which turns it away from that heading first (SPEC §4.1's beta
  /// term). The turn in place to the final heading follows.
  Twist2D closeAlongHeading(const TrackingError& error) const;
  Twist2D alignStep(const Pose2D& pose, ControllerOutput& output);
  /// The zero command after the final turn, until the pose is still; then reached, or the turn
  /// (or the approach) again when the robot came to rest outside a tolerance.
  Twist2D settleStep(const Pose2D& pose);
  void updateDirection(const Pose2D& pose);
  /// The clock rate that keeps the reference under the speed cap at this trajectory time.
  double clockRate(double clock);
  /// Takes `time` as the current cycle's; returns the time since the last cycle [s] (0 for the
  /// first, never negative).
  double advanceTime(double time);
  /// True when the last command turns so fast that stopping the turn would swing the heading by
  /// more than yaw_tolerance: a trajectory from rest then starts with a turn in place.
  bool stillTurning() const;
  /// Heading gain of the law in charge: the linear law under the final turn's braking [1/s].
  double alignGain() const;
  /// The turn rate in place towards a heading error [rad/s], as fast as the limits allow
  /// (turnInPlaceRate), slowing to the linear law `gain` within stop_band [rad].
  double turnRate(double heading_error, double gain, double stop_band) const;
  /// The final turn's rate: it stops within half the yaw tolerance (alignStep).
  double alignTurnRate(double heading_error) const;

  ControllerParams params_;
  ControlPhase phase_ = ControlPhase::kIdle;
  ControlMode active_law_ = ControlMode::kPointToPoint;  ///< Law of the running task
  bool goal_reached_ = false;

  std::vector<Pose2D> waypoints_;
  std::size_t waypoint_index_ = 0;
  DriveDirection direction_ = DriveDirection::kForward;
  bool direction_chosen_ = false;
  /// kApproach after a trajectory's end: closing along the heading (closeAlongHeading)
  bool closing_on_path_ = false;
  bool settling_ = false;       ///< kAlign: the turn has stopped, waiting for the robot to be still
  Pose2D settle_pose_;          ///< Where the still window began
  double settle_since_ = 0.0;   ///< Its pose stamp [s]
  double stopped_since_ = 0.0;  ///< Pose stamp when the turn stopped [s]
  double pose_time_ = 0.0;      ///< Stamp of the pose of this update [s]

  std::shared_ptr<const ReferenceTrajectory> trajectory_;
  /// A hand-over waiting for its start time (see setTrajectory()).
  std::shared_ptr<const ReferenceTrajectory> pending_;
  double pending_start_ = 0.0;
  double pending_heading_ = 0.0;
  double trajectory_start_ = 0.0;
  double final_heading_ = 0.0;
  double clock_shift_ = 0.0;  ///< [s] added to the start: late reception plus the initial turn
  bool trajectory_clock_started_ = false;
  double trajectory_clock_ = 0.0;  ///< [s] of the last update
  double clock_rate_ = 1.0;        ///< Trajectory seconds per second, in [0, 1]
  double speed_cap_ = std::numeric_limits<double>::infinity();  ///< setReferenceSpeedCap [m/s]
  double speed_cap_acceleration_ = 1.0;                         ///< [m/s^2]
  double cycle_dt_ = 0.0;  ///< Time since the previous update [s]

  Twist2D last_command_;
  double control_period_ = 0.0;  ///< setControlPeriod [s], 0 = no cap on the ramp step
  double last_time_ = 0.0;
  bool has_last_time_ = false;
};

}  // namespace diff_drive_nav
