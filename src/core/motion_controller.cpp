#include "diff_drive_nav/core/motion_controller.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "diff_drive_nav/core/angles.h"
#include "diff_drive_nav/core/robot_params.h"
#include "diff_drive_nav/core/validation.h"

namespace diff_drive_nav
{
namespace
{
/// The controller aims at this fraction of the goal tolerances: it turns in place once within
/// kAimFraction * xy_tolerance and stops once within kAimFraction * yaw_tolerance, so the lag of
/// real actuators and the coasting after the stop leave the robot inside the tolerances rather
/// than on their edge. It drives again only when pushed outside the full xy_tolerance: the gap
/// between entering and leaving the turn keeps it from creeping back and forth at the goal.
constexpr double kAimFraction = 0.5;

/// Below this reference speed the ramp of the clock rate is computed as at this speed [m/s]:
/// near the trajectory's ends the reference is slow and the rate may rise quickly.
constexpr double kMinRampSpeed = 0.05;
/// A trajectory taking over while tracking that starts at least this fast is a hand-over from
/// the moving reference (no turn in place) [m/s]; a slower one starts as from rest.
constexpr double kMovingStartSpeed = 1e-3;
/// After a trajectory, the robot closes the last distance to its end along its own heading
/// while the end lies within this fraction of the aim radius of that heading line (its lateral
/// offset): it then stops well inside the aim radius. Further off, the point-to-point law.
constexpr double kOnPathFraction = 0.5;

/// Turns in place (TurnProfile) brake at this share of max_angular_acceleration: the rest is
/// the margin for the wheels' lag behind the command.
constexpr double kTurnBrakingShare = 0.9;
/// The wheels' lag behind a new turn rate [s], on top of the pose's age: about the closed
/// wheel-speed loop's time constant (45 ms, config/motor_driver.yaml) less what the braking
/// share absorbs.
constexpr double kTurnLag = 0.03;

}  // namespace

std::string toString(ControlMode mode)
{
  switch (mode)
  {
    case ControlMode::kTracking:
      return "tracking";
    case ControlMode::kPointToPoint:
      return "point_to_point";
    case ControlMode::kLyapunov:
      return "lyapunov";
  }
  return "unknown";
}

ControlMode parseControlMode(const std::string& name)
{
  return parseChoice("mode", name,
                     {ControlMode::kTracking, ControlMode::kPointToPoint, ControlMode::kLyapunov});
}

std::string toString(ControlPhase phase)
{
  switch (phase)
  {
    case ControlPhase::kIdle:
      return "idle";
    case ControlPhase::kTurnToStart:
      return "turn_to_start";
    case ControlPhase::kTracking:
      return "tracking";
    case ControlPhase::kApproach:
      return "approach";
    case ControlPhase::kAlign:
      return "align";
    case ControlPhase::kReached:
      return "reached";
  }
  return "unknown";
}

void ControllerParams::validate() const
{
  point_to_point.validate();
  lyapunov.validate();
  tracking.validate();
  limits.validate();
  requirePositive("xy_tolerance", xy_tolerance);
  requirePositive("yaw_tolerance", yaw_tolerance);
  requireInRange("reverse_hysteresis", reverse_hysteresis, 0.0, M_PI / 2.0, Bound::kClosed,
                 Bound::kOpen);
  requireInRange("start_turn_threshold", start_turn_threshold, 0.0, M_PI, Bound::kOpen,
                 Bound::kClosed);
  requirePositive("waypoint_tolerance", waypoint_tolerance);
}

void ControllerNodeParams::validate() const
{
  requirePositive("rate", rate);
  requirePositive("pose_timeout", pose_timeout);
  requireInRange("tick_offset", tick_offset, 0.0, 1.0 / rate, Bound::kClosed, Bound::kOpen);
  requirePositive("max_trajectory_age", max_trajectory_age);
  requireNonEmpty("map_frame", map_frame, "a frame");
  requireNonEmpty("odom_frame", odom_frame, "a frame");
  requireNonEmpty("base_frame", base_frame, "a frame");
}

MotionController::MotionController(const ControllerParams& params) : params_(params)
{
  params_.validate();
}

void MotionController::setParams(const ControllerParams& params)
{
  params.validate();
  params_ = params;
}

void MotionController::setGoal(const Pose2D& goal)
{
  setWaypoints({goal});
}

void MotionController::setWaypoints(const std::vector<Pose2D>& waypoints)
{
  if (waypoints.empty())
  {
    stop();
    return;
  }
  waypoints_ = waypoints;
  waypoint_index_ = 0;
  closing_on_path_ = false;
  trajectory_.reset();
  pending_.reset();
  active_law_ =
      params_.mode == ControlMode::kLyapunov ? ControlMode::kLyapunov : ControlMode::kPointToPoint;
  phase_ = ControlPhase::kApproach;
  direction_chosen_ = false;
  goal_reached_ = false;
  settling_ = false;
}

void MotionController::setTrajectory(std::shared_ptr<const ReferenceTrajectory> trajectory,
                                     double start_time, double final_heading)
{
  if (!trajectory)
  {
    stop();
    return;
  }
  if (phase_ == ControlPhase::kTracking && trajectory_ && has_last_time_ && start_time > last_time_)
  {
    pending_ = std::move(trajectory);
    pending_start_ = start_time;
    pending_heading_ = final_heading;
    return;
  }
  pending_.reset();
  trajectory_ = std::move(trajectory);
  trajectory_start_ = start_time;
  final_heading_ = final_heading;
  clock_shift_ = 0.0;
  trajectory_clock_started_ = false;
  trajectory_clock_ = 0.0;
  clock_rate_ = 1.0;
  speed_cap_ = std::numeric_limits<double>::infinity();
  waypoints_.clear();
  active_law_ = ControlMode::kTracking;
  phase_ = ControlPhase::kTracking;
  goal_reached_ = false;
  settling_ = false;
}

void MotionController::stop()
{
  phase_ = ControlPhase::kIdle;
  trajectory_.reset();
  pending_.reset();
  waypoints_.clear();
  goal_reached_ = false;
  settling_ = false;
}

void MotionController::setReferenceSpeedCap(double max_speed, double acceleration)
{
  speed_cap_ = std::max(0.0, max_speed);
  speed_cap_acceleration_ = acceleration;
}

const ReferenceTrajectory* MotionController::trackedTrajectory() const
{
  const bool tracking = phase_ == ControlPhase::kTracking || phase_ == ControlPhase::kTurnToStart;
  return tracking ? trajectory_.get() : nullptr;
}

double MotionController::clockRate(double clock)
{
  const double speed = std::abs(trajectory_->at(std::max(0.0, clock)).v);
  const double wanted = speed <= speed_cap_ ? 1.0 : speed_cap_ / speed;
  // The reference speed is rate * speed: it rises by at most the cap's acceleration per second
  // and falls by at most max_linear_acceleration (the caller's braking curve asks for less; a
  // cap that jumps with the range noise of one scan must not ask for more than the robot can).
  const double per_speed = cycle_dt_ / std::max(speed, kMinRampSpeed);
  const double max_braking = params_.limits.acceleration.max_linear;
  const double fall = max_braking > 0.0 ? max_braking * per_speed : 1.0;
  clock_rate_ = std::clamp(wanted, clock_rate_ - fall,
                           std::min(1.0, clock_rate_ + speed_cap_acceleration_ * per_speed));
  return clock_rate_;
}

bool MotionController::stillTurning() const
{
  // A trajectory from rest assumes a robot at rest. One still turning at up to
  // max_angular_speed (the turn in place of the task before) would overshoot the start heading
  // by omega^2 / (2 a) while the reference drives off: 0.45 rad and 6 cm off the path from
  // 1.9 rad/s in willow's exploration. It brakes its turn onto the start heading first.
  const double max_acceleration = params_.limits.acceleration.max_angular;
  if (max_acceleration <= 0.0)
    return false;  // the turn stops at once
  const double omega = last_command_.omega;
  return omega * omega / (2.0 * max_acceleration) > params_.yaw_tolerance;
}

double MotionController::alignGain() const
{
  return active_law_ == ControlMode::kLyapunov ? params_.lyapunov.k_omega
                                               : params_.point_to_point.k_alpha;
}

double MotionController::alignTurnRate(double heading_error) const
{
  return turnRate(heading_error, alignGain(), kAimFraction * params_.yaw_tolerance);
}

double MotionController::turnRate(double heading_error, double gain, double stop_band) const
{
  const double max_acceleration = params_.limits.acceleration.max_angular;
  TurnProfile profile;
  profile.max_rate = params_.limits.max_angular_speed;
  profile.braking = max_acceleration > 0.0 ? kTurnBrakingShare * max_acceleration
                                           : std::numeric_limits<double>::infinity();
  profile.gain = gain;
  profile.stop_band = stop_band;
  profile.lag = kTurnLag + std::max(0.0, last_time_ - pose_time_);
  return turnInPlaceRate(heading_error, last_command_.omega, profile);
}

void MotionController::startApproach(const Pose2D& pose)
{
  phase_ = ControlPhase::kApproach;
  direction_chosen_ = false;
  settling_ = false;
  closing_on_path_ = false;
  updateDirection(pose);
}

void MotionController::updateDirection(const Pose2D& pose)
{
  const double bearing = std::abs(forwardBearing(pose, waypoints_[waypoint_index_]));
  if (!direction_chosen_)
  {
    direction_ = bearing <= M_PI / 2.0 ? DriveDirection::kForward : DriveDirection::kBackward;
    direction_chosen_ = true;
  }
  else if (direction_ == DriveDirection::kForward &&
           bearing > M_PI / 2.0 + params_.reverse_hysteresis)
  {
    direction_ = DriveDirection::kBackward;
  }
  else if (direction_ == DriveDirection::kBackward &&
           bearing < M_PI / 2.0 - params_.reverse_hysteresis)
  {
    direction_ = DriveDirection::kForward;
  }
}

Twist2D MotionController::trackingStep(const Pose2D& pose, double time, ControllerOutput& output)
{
  if (!trajectory_clock_started_)
  {
    // A trajectory that arrives after its start time starts now rather than half-way through.
    clock_shift_ = std::max(0.0, time - trajectory_start_);
    trajectory_clock_started_ = true;
    const double start_heading = trajectory_->at(0.0).pose.theta;
    if (std::abs(angleDifference(pose.theta, start_heading)) > params_.start_turn_threshold ||
        stillTurning())
      phase_ = ControlPhase::kTurnToStart;
  }
  if (phase_ == ControlPhase::kTurnToStart)
  {
    // The reference waits at its start: the clock shift grows by the time the turn takes.
    clock_shift_ = std::max(clock_shift_, time - trajectory_start_);
    output.reference = trajectory_->at(0.0);
    output.tracking = trackingError(pose, output.reference.pose);
    if (std::abs(output.tracking.e3) > params_.yaw_tolerance || stillTurning())
      return {0.0, turnRate(-output.tracking.e3, params_.tracking.k3, params_.yaw_tolerance)};
    phase_ = ControlPhase::kTracking;
  }

  double clock = time - trajectory_start_ - clock_shift_;
  // Time scaling: a slowed clock lags behind the time by what the slow-down has cost.
  const double rate = clock < trajectory_->duration() ? clockRate(clock) : 1.0;
  clock_shift_ += (1.0 - rate) * cycle_dt_;
  clock -= (1.0 - rate) * cycle_dt_;
  trajectory_clock_ = clock;
  if (clock >= trajectory_->duration())
  {
    // The reference has stopped: the tracking law is no longer controllable (SPEC §4.3), so the
    // point-to-point law settles the final position and heading.
    Pose2D goal = trajectory_->at(trajectory_->duration()).pose;
    goal.theta = final_heading_;
    waypoints_ = {goal};
    waypoint_index_ = 0;
    active_law_ = ControlMode::kPointToPoint;
    startApproach(pose);
    closing_on_path_ = true;
    return approachStep(pose, output);
  }

  output.reference = trajectory_->at(std::max(0.0, clock));
  output.reference.v *= rate;
  output.reference.omega *= rate;
  output.tracking = trackingError(pose, output.reference.pose);
  Twist2D command = trackingLaw(output.tracking, output.reference, params_.tracking);
  // A reference the speed cap holds (an obstacle ahead): the robot waits as well and may only
  // turn in place. The law would close its position error to the reference, wherever that is:
  // a robot waiting before a post, handed a trajectory that started beyond it, drove backwards
  // into the post while its reference stood still.
  if (rate <= 0.0)
    command.v = 0.0;
  return command;
}

Twist2D MotionController::approachStep(const Pose2D& pose, ControllerOutput& output)
{
  const bool last_waypoint = waypoint_index_ + 1 == waypoints_.size();
  const Pose2D& goal = waypoints_[waypoint_index_];
  const double distance = std::hypot(goal.x - pose.x, goal.y - pose.y);
  if (!last_waypoint && distance < params_.waypoint_tolerance)
  {
    ++waypoint_index_;
    direction_chosen_ = false;
    return approachStep(pose, output);
  }
  if (last_waypoint && distance < kAimFraction * params_.xy_tolerance)
  {
    phase_ = ControlPhase::kAlign;
    return alignStep(pose, output);
  }

  if (closing_on_path_)
  {
    output.polar = polarError(pose, goal, direction_);
    const TrackingError error = trackingError(pose, goal);
    if (std::abs(error.e2) < kOnPathFraction * kAimFraction * params_.xy_tolerance)
      return closeAlongHeading(error);
    closing_on_path_ = false;  // off the heading line: only the point law gets there
  }
  if (active_law_ == ControlMode::kLyapunov)
  {
    output.polar = polarError(pose, goal, DriveDirection::kForward);
    return lyapunovLaw(output.polar, params_.lyapunov);
  }
  updateDirection(pose);
  output.direction = direction_;
  output.polar = polarError(pose, goal, direction_);
  return pointToPointLaw(output.polar, direction_, params_.point_to_point);
}

Twist2D MotionController::closeAlongHeading(const TrackingError& error) const
{
  // The tracking law with its reference at rest at the trajectory's end (v_r = omega_r = 0),
  // without its heading term: the final turn follows at once, and a turn towards the path's
  // heading now would only have to be undone by it. (A time-optimal profile along the heading
  // instead of k1's exponential saved 0.08 s in bench_controller but crossed the aim radius so
  // fast that the motors' lag carried the robot 19 mm on.)
  return {-params_.tracking.k1 * error.e1, 0.0};
}

Twist2D MotionController::alignStep(const Pose2D& pose, ControllerOutput& output)
{
  const Pose2D& goal = waypoints_.back();
  output.polar = polarError(pose, goal, direction_);
  if (output.polar.rho > params_.xy_tolerance)
  {
    startApproach(pose);
    return approachStep(pose, output);
  }
  if (settling_)
    return settleStep(pose);
  const double heading_error = angleDifference(goal.theta, pose.theta);
  if (std::abs(heading_error) < kAimFraction * params_.yaw_tolerance)
  {
    // The turn stops here, but the robot is not there yet: the wheels spin down after the zero
    // command, and the pose may lag the robot (a loaded machine). The goal is reached only
    // where the robot comes to rest.
    settling_ = true;
    settle_pose_ = pose;
    settle_since_ = pose_time_;
    stopped_since_ = pose_time_;
    return {};
  }
  return {0.0, alignTurnRate(heading_error)};
}

Twist2D MotionController::settleStep(const Pose2D& pose)
{
  const Pose2D& goal = waypoints_.back();
  const bool moved =
      std::hypot(pose.x - settle_pose_.x, pose.y - settle_pose_.y) > kSettleDistance ||
      std::abs(angleDifference(pose.theta, settle_pose_.theta)) > kSettleYaw;
  if (pose_time_ < stopped_since_)
    stopped_since_ = pose_time_;  // the clock went back (a restarted simulator)
  if (moved || pose_time_ < settle_since_)
  {
    settle_pose_ = pose;  // still moving: the still window starts again here
    settle_since_ = pose_time_;
  }
  if (pose_time_ - settle_since_ < kSettleTime && pose_time_ - stopped_since_ < kMaxSettleTime)
    return {};
  // At rest. Outside a tolerance (it coasted, or the pose was late when the turn stopped): turn
  // (or approach) again, from close by and so slowly; inside: reached.
  settling_ = false;
  const double heading_error = angleDifference(goal.theta, pose.theta);
  if (std::abs(heading_error) > params_.yaw_tolerance)
    return {0.0, alignTurnRate(heading_error)};
  phase_ = ControlPhase::kReached;
  goal_reached_ = true;
  return {};
}

double MotionController::advanceTime(double time)
{
  const double dt = has_last_time_ ? std::max(0.0, time - last_time_) : 0.0;
  last_time_ = time;
  has_last_time_ = true;
  return dt;
}

void MotionController::holdWithoutPose(double time)
{
  const double held = advanceTime(time);
  last_command_ = Twist2D{};
  if (phase_ != ControlPhase::kTracking || !trajectory_clock_started_)
    return;  // no reference moving yet (turn_to_start's clock already waits for the turn)
  clock_shift_ += held;
  clock_rate_ = 0.0;
  if (pending_)
    pending_start_ += held;  // it continues the reference from where it now waits
}

ControllerOutput MotionController::update(const Pose2D& pose, double time, double pose_time)
{
  pose_time_ = pose_time;
  const double dt = advanceTime(time);
  cycle_dt_ = dt;

  if (pending_ && (time >= pending_start_ || phase_ != ControlPhase::kTracking))
  {
    // The hand-over: the new trajectory starts where the reference is now, moving as it moves.
    // (When the old one ended first, or the new one starts at rest, it starts as any other,
    // with a turn in place if its heading differs.)
    std::shared_ptr<const ReferenceTrajectory> next = std::move(pending_);
    const double next_speed = std::abs(next->at(0.0).v);
    const bool handover = phase_ == ControlPhase::kTracking && next_speed >= kMovingStartSpeed;
    // The reference's speed carries over, an obstacle slow-down in force with it. A trajectory
    // handed over at the old one's own speed runs at the old rate; one that starts at the
    // slowed speed itself (a braking from it, core/braking.h) at its own timing: whichever of
    // the two speeds the new start is nearer to.
    const double rate = clock_rate_;
    const double cap = speed_cap_;
    const double own_speed =
        handover ? std::abs(trajectory_->at(std::max(0.0, trajectory_clock_)).v) : 0.0;
    const bool at_own_speed =
        std::abs(next_speed - own_speed) <= std::abs(next_speed - rate * own_speed);
    pending_.reset();
    setTrajectory(std::move(next), pending_start_, pending_heading_);
    if (handover)
    {
      trajectory_clock_started_ = true;  // no turn in place: the heading is the reference's
      clock_rate_ = at_own_speed ? rate : 1.0;
      speed_cap_ = cap;  // the obstacle is still there
    }
  }

  ControllerOutput output;
  Twist2D requested;
  switch (phase_)
  {
    case ControlPhase::kTurnToStart:
    case ControlPhase::kTracking:
      requested = trackingStep(pose, time, output);
      break;
    case ControlPhase::kApproach:
      requested = approachStep(pose, output);
      break;
    case ControlPhase::kAlign:
      requested = alignStep(pose, output);
      break;
    case ControlPhase::kIdle:
    case ControlPhase::kReached:
      break;
  }

  const bool stopped = phase_ == ControlPhase::kIdle || phase_ == ControlPhase::kReached ||
                       (phase_ == ControlPhase::kAlign && settling_);
  // Stopping is never ramped: at the goal the command is already small, and a cancel must stop.
  // A late cycle ramps over at most two control periods (setControlPeriod).
  const double ramp_dt = control_period_ > 0.0 ? std::min(dt, 2.0 * control_period_) : dt;
  output.command =
      stopped ? Twist2D{} : limitTwist(requested, last_command_, ramp_dt, params_.limits);
  last_command_ = output.command;
  output.phase = phase_;
  output.goal_reached = goal_reached_;
  return output;
}

}  // namespace diff_drive_nav
