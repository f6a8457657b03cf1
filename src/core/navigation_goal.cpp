#include "diff_drive_nav/core/navigation_goal.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "diff_drive_nav/core/robot_params.h"
#include "diff_drive_nav/core/validation.h"

namespace diff_drive_nav
{
namespace
{
/// move_base's isQuaternionValid thresholds.
constexpr double kMinSquaredLength = 1e-6;
constexpr double kMaxVerticalError = 1e-3;
/// The feedback rate move_base clients may expect at least [Hz].
constexpr double kMinFeedbackRate = 5.0;
}  // namespace

std::string quaternionProblem(const Quaternion& q)
{
  if (!std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z) || !std::isfinite(q.w))
    return "the goal's orientation quaternion has a NaN or infinite component";
  const double squared = q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w;
  if (squared < kMinSquaredLength)
    return "the goal's orientation quaternion has length close to zero";
  // z of the rotated vertical axis: 1 - 2 (x^2 + y^2) for the normalised quaternion.
  const double vertical = 1.0 - 2.0 * (q.x * q.x + q.y * q.y) / squared;
  if (std::abs(vertical - 1.0) > kMaxVerticalError)
  {
    std::ostringstream text;
    text << "the goal's orientation quaternion (" << q.x << ", " << q.y << ", " << q.z << ", "
         << q.w << ") tilts the vertical axis: a navigation goal must keep z vertical";
    return text.str();
  }
  return "";
}

double yawOfValidQuaternion(const Quaternion& q)
{
  const double n = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
  const double x = q.x / n, y = q.y / n, z = q.z / n, w = q.w / n;
  return std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
}

std::string positionProblem(double x, double y, double z)
{
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
    return "the goal's position has a NaN or infinite coordinate";
  return "";
}

void NavigationServerParams::validate() const
{
  requireNonEmpty("global_frame", global_frame, "a frame");
  requireNonEmpty("robot_frame", robot_frame, "a frame");
  requireAtLeast("feedback_rate", feedback_rate, kMinFeedbackRate);
  requirePositive("transform_timeout", transform_timeout);
  requirePositive("plan_timeout", plan_timeout);
  requirePositive("controller_timeout", controller_timeout);
  requirePositive("pose_timeout", pose_timeout);
  requirePositive("max_blocked_time", max_blocked_time);
  requirePositive("brake_timeout", brake_timeout);
  requirePositive("waypoint_tolerance", waypoint_tolerance);
}

void BlockageBudget::update(bool stopped, double time)
{
  if (stopped && !stopped_)
    stopped_since_ = time;
  else if (!stopped && stopped_)
    accumulated_ += std::max(0.0, time - stopped_since_);
  stopped_ = stopped;
}

double BlockageBudget::blockedTime(double time) const
{
  return accumulated_ + (stopped_ ? std::max(0.0, time - stopped_since_) : 0.0);
}

bool BlockageBudget::recover(double time)
{
  if (recovered_ || blockedTime(time) <= max_blocked_time_)
    return false;
  recovered_ = true;
  accumulated_ = 0.0;
  stopped_since_ = time;
  return true;
}

bool BlockageBudget::recoverNow(double time)
{
  if (recovered_)
    return false;
  recovered_ = true;
  accumulated_ = 0.0;
  stopped_since_ = time;
  return true;
}

bool BlockageBudget::giveUp(double time) const
{
  return recovered_ && blockedTime(time) > max_blocked_time_;
}

WaypointCounter::WaypointCounter(std::vector<Pose2D> waypoints, double tolerance)
    : waypoints_(std::move(waypoints)), tolerance_(tolerance)
{
}

std::size_t WaypointCounter::update(double x, double y)
{
  while (passed_ + 1 < waypoints_.size() &&
         std::hypot(x - waypoints_[passed_].x, y - waypoints_[passed_].y) <= tolerance_)
    ++passed_;
  return passed_;
}

std::size_t WaypointCounter::current() const
{
  if (waypoints_.empty())
    return 0;
  return std::min(passed_, waypoints_.size() - 1);
}

TrajectoryProgress::TrajectoryProgress(const ReferenceTrajectory& trajectory, double step)
    : step_(step), duration_(trajectory.duration())
{
  requirePositive("step", step);
  const auto intervals = static_cast<std::size_t>(std::ceil(duration_ / step_));
  lengths_.reserve(intervals + 1);
  lengths_.push_back(0.0);
  Pose2D previous = trajectory.at(0.0).pose;
  for (std::size_t k = 1; k <= intervals; ++k)
  {
    const Pose2D pose = trajectory.at(std::min(duration_, step_ * static_cast<double>(k))).pose;
    lengths_.push_back(lengths_.back() + std::hypot(pose.x - previous.x, pose.y - previous.y));
    previous = pose;
  }
}

double TrajectoryProgress::remainingDistance(double t) const
{
  if (lengths_.size() < 2)
    return 0.0;
  const double clamped = std::clamp(t, 0.0, duration_);
  const double index = clamped / step_;
  const auto k = std::min(static_cast<std::size_t>(index), lengths_.size() - 2);
  // The last interval may be shorter than the step.
  const double t0 = step_ * static_cast<double>(k);
  const double t1 = std::min(duration_, t0 + step_);
  const double fraction = t1 > t0 ? std::clamp((clamped - t0) / (t1 - t0), 0.0, 1.0) : 1.0;
  const double travelled = lengths_[k] + fraction * (lengths_[k + 1] - lengths_[k]);
  return std::max(0.0, lengths_.back() - travelled);
}

double TrajectoryProgress::remainingTime(double t) const
{
  return std::max(0.0, duration_ - std::max(0.0, t));
}

}  // namespace diff_drive_nav
