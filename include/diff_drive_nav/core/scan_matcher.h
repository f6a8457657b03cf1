/// \file
/// Scan matching against an occupancy grid (docs/localization.md): a correlative search over a
/// window of poses on a smoothed score of the grid (the start, and a lost robot), then
/// Gauss-Newton on the signed distance field (every scan), seeded by wheel odometry. ROS-free.
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

#include "diff_drive_nav/core/distance_field.h"
#include "diff_drive_nav/core/types.h"

namespace diff_drive_nav
{
/// One laser scan as ranges, as sensor_msgs/LaserScan has them (REP 117 for the special values).
struct RangeScan
{
  double angle_min = 0.0;        ///< Direction of the first beam in the laser frame [rad]
  double angle_increment = 0.0;  ///< Between beams [rad]
  double range_min = 0.0;        ///< Shorter readings are not returns [m]
  double range_max = 0.0;        ///< Longer readings are not returns [m]
  std::vector<float> ranges;     ///< [m]; +inf = nothing within range_max, NaN = no reading
};

/// A scan turned into points in the robot's base frame.
struct ScanPoints
{
  Pose2D sensor;                       ///< The laser's pose in the base frame [m, rad]
  std::vector<Eigen::Vector2d> hits;   ///< Returns, in the base frame [m]
  std::vector<Eigen::Vector2d> clear;  ///< Beam ends at range_max without a return (+inf) [m]
  int invalid = 0;  ///< Readings dropped: NaN, -inf, out of [range_min, range_max], bad angles
};

/// Converts ranges into base-frame points. Every reading that is not a finite range within
/// [range_min, range_max] is dropped and counted in `invalid`, except +inf (no return within
/// range, REP 117), which becomes a clear-space beam end at range_max.
/// \param sensor  Pose of the laser frame in the base frame
ScanPoints toScanPoints(const RangeScan& scan, const Pose2D& sensor);

/// Fewer returns than this cannot pin down a pose (three unknowns, and outliers): a match of
/// such a scan is not valid.
constexpr int kMinMatchPoints = 10;

/// The matcher's parameters (config/localizer.yaml).
struct ScanMatcherParams
{
  /// Residuals (distance to the nearest wall) beyond this are outliers: zero weight [m], > 0.
  double max_residual = 0.2;
  /// Huber threshold of the residual weights [m], > 0.
  double huber_delta = 0.03;
  /// A return within this of a wall counts as explained (match quality) [m], > 0.
  double inlier_distance = 0.1;
  /// Gauss-Newton iterations at most, >= 1.
  int max_iterations = 20;
  /// Converged when a step is smaller than this [m, and rad for the heading], > 0.
  double convergence = 1e-5;
  /// Std. dev. of the prior on the seed (weighs only where the scan does not constrain the pose,
  /// e.g. along a corridor) [m], [rad], > 0.
  double prior_linear_sigma = 0.1;
  double prior_angular_sigma = 0.1;
  /// Expected std. dev. of a return's distance to its wall (laser noise and the map's cells)
  /// [m], > 0: weighs the returns against the prior, and floors the covariance.
  double residual_sigma = 0.01;
  /// Correlative search: half-widths of the window around the seed [m], [rad], >= 0.
  double search_linear_window = 0.5;
  double search_angular_window = 0.35;
  /// Correlative search: heading step [rad], > 0 (the translation step is one cell).
  double search_angular_step = 0.01;
  /// Correlative search: width of the smoothed score, exp(-d^2 / (2 sigma^2)) [m], > 0.
  double search_sigma = 0.05;
  /// At most this many returns are used for matching (evenly thinned), >= 10.
  int max_points = 720;

  /// Throws std::invalid_argument naming the first parameter that breaks its rule.
  void validate() const;
};

/// What a match found.
struct MatchResult
{
  bool valid = false;  ///< false: too few returns, or an empty field (pose = the seed)
  std::string error;   ///< Why not valid
  Pose2D pose;         ///< The base frame's pose in the map [m, rad]
  /// Covariance of (x, y, theta) [m^2, m rad, rad^2]: residual variance * inverse information.
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();
  double quality = 0.0;       ///< Share of returns within inlier_distance of a wall, in [0, 1]
  double rms_residual = 0.0;  ///< RMS distance of the inlying returns to the walls [m]
  int points = 0;             ///< Returns used
  int iterations = 0;         ///< Gauss-Newton iterations done
  double search_score = 0.0;  ///< Best correlative score, in [0, 1] (0: no search)
};

/// Matches scans against a distance field. Holds the smoothed score grid of the correlative
/// search, so one matcher serves one field: call setField again when the map changes.
class ScanMatcher
{
public:
  /// \throws std::invalid_argument when params.validate() does
  explicit ScanMatcher(const ScanMatcherParams& params);

  const ScanMatcherParams& params() const { return params_; }

  /// The field to match against (copied); its score grid is rebuilt.
  void setField(const DistanceField& field);
  const DistanceField& field() const { return field_; }

  /// Gauss-Newton from the seed: a pose error of a few cells converges.
  MatchResult refine(const ScanPoints& scan, const Pose2D& seed) const;

  /// Correlative search over the window around the seed, then refine() from the best pose:
  /// recovers errors up to the window (0.5 m, 0.35 rad by default).
  MatchResult search(const ScanPoints& scan, const Pose2D& seed) const;
  /// The same over a window of the given half-widths [m], [rad] (>= 0).
  MatchResult search(const ScanPoints& scan, const Pose2D& seed, double linear_window,
                     double angular_window) const;

  /// Share of the returns within inlier_distance of a wall with the robot at pose, in [0, 1].
  double quality(const ScanPoints& scan, const Pose2D& pose) const;

private:
  /// The returns used for matching (thinned to max_points).
  std::vector<Eigen::Vector2d> selectPoints(const ScanPoints& scan) const;
  MatchResult refinePoints(const std::vector<Eigen::Vector2d>& points, const Pose2D& seed) const;

  ScanMatcherParams params_;
  DistanceField field_;
  std::vector<float> score_;  ///< Correlative score per cell, exp(-d^2 / (2 sigma^2))
};

}  // namespace diff_drive_nav
