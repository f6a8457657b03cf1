/// \file
/// Records of the simulator's true pose, ROS-free: the recent history that map -> odom is
/// computed from at the odometry's stamp (PoseHistory), and the trail of where the robot went
/// (PoseTrail, ~trail). Times are seconds on the simulation's clock (since step 0).
#pragma once

#include <cstddef>
#include <deque>
#include <vector>

#include "diff_drive_nav/core/types.h"

namespace diff_drive_nav
{
/// A pose at a time.
struct StampedPose
{
  double time = 0.0;  ///< [s]
  Pose2D pose;        ///< [m, m, rad]
};

/// The true poses of the last `span` seconds, one per physics step.
class PoseHistory
{
public:
  /// \param span  How far back the history reaches [s], > 0 (the odometry is never older)
  /// \throws std::invalid_argument when span is not positive
  explicit PoseHistory(double span);

  /// Appends the pose at `time` [s] (non-decreasing) and drops what is older than the span
  /// before it; the last two poses always stay.
  void add(double time, const Pose2D& pose);

  /// The pose nearest to `time` [s] (the later one on a tie); the oldest before the history,
  /// the newest after it.
  /// \throws std::logic_error when nothing was added yet
  Pose2D at(double time) const;

  std::size_t size() const { return poses_.size(); }

private:
  double span_;
  std::deque<StampedPose> poses_;
};

/// Parameters of the trail (~trail_spacing, ~trail_max_poses of the simulator).
struct PoseTrailParams
{
  double spacing = 0.02;  ///< Distance between trail poses [m], > 0
  /// Beyond this many, every second pose of the older half is dropped at once, >= 2
  int max_poses = 4000;

  /// Throws std::invalid_argument naming the first field that breaks its rule.
  void validate() const;
};

/// Where the robot went: a pose each time it has moved `spacing` from the last one kept; at most
/// max_poses, the older ones decimated (the first is always kept).
class PoseTrail
{
public:
  /// \throws std::invalid_argument when params.validate() does
  explicit PoseTrail(const PoseTrailParams& params);

  /// Keeps the pose when it lies `spacing` or more from the last one kept (the first always).
  /// \return whether it was kept
  bool add(double time, const Pose2D& pose);

  /// The poses kept, oldest first.
  const std::vector<StampedPose>& poses() const { return poses_; }

private:
  PoseTrailParams params_;
  std::vector<StampedPose> poses_;
};

}  // namespace diff_drive_nav
