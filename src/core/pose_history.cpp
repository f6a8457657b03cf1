#include "diff_drive_nav/core/pose_history.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <stdexcept>
#include <string>

#include "diff_drive_nav/core/robot_params.h"
#include "diff_drive_nav/core/validation.h"

namespace diff_drive_nav
{
PoseHistory::PoseHistory(double span) : span_(span)
{
  requirePositive("span", span);
}

void PoseHistory::add(double time, const Pose2D& pose)
{
  poses_.push_back({time, pose});
  while (poses_.size() > 2 && time - poses_.front().time > span_)
    poses_.pop_front();
}

Pose2D PoseHistory::at(double time) const
{
  if (poses_.empty())
    throw std::logic_error("PoseHistory::at: no pose recorded yet");
  const auto later =
      std::lower_bound(poses_.begin(), poses_.end(), time,
                       [](const StampedPose& entry, double t) { return entry.time < t; });
  if (later == poses_.end())
    return poses_.back().pose;
  if (later == poses_.begin())
    return later->pose;
  const auto earlier = std::prev(later);
  return (time - earlier->time) < (later->time - time) ? earlier->pose : later->pose;
}

void PoseTrailParams::validate() const
{
  requirePositive("trail_spacing", spacing);
  requireAtLeast("trail_max_poses", max_poses, 2);
}

PoseTrail::PoseTrail(const PoseTrailParams& params) : params_(params)
{
  params_.validate();
}

bool PoseTrail::add(double time, const Pose2D& pose)
{
  if (!poses_.empty())
  {
    const Pose2D& last = poses_.back().pose;
    if (std::hypot(pose.x - last.x, pose.y - last.y) < params_.spacing)
      return false;
  }
  poses_.push_back({time, pose});
  if (static_cast<int>(poses_.size()) > params_.max_poses)
  {
    // Every second pose of the older half goes (amortised: a quarter at once): the trail keeps
    // the whole way, the recent half at `spacing`, older parts coarser the older they are, and
    // never more than max_poses (bytes in memory and in each ~trail message bounded).
    const std::size_t older = poses_.size() / 2;
    std::size_t kept = 0;
    for (std::size_t i = 0; i < older; i += 2)
      poses_[kept++] = poses_[i];
    const auto recent = poses_.begin() + static_cast<std::ptrdiff_t>(older);
    std::move(recent, poses_.end(), poses_.begin() + static_cast<std::ptrdiff_t>(kept));
    poses_.resize(kept + (poses_.size() - older));
  }
  return true;
}

}  // namespace diff_drive_nav
