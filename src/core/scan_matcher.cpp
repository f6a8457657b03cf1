#include "diff_drive_nav/core/scan_matcher.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "diff_drive_nav/core/angles.h"
#include "diff_drive_nav/core/robot_params.h"
#include "diff_drive_nav/core/validation.h"

namespace diff_drive_nav
{
namespace
{
/// Largest Gauss-Newton step: the bilinear field is only trusted about a cell away [cells],
/// and a heading step [rad].
constexpr double kMaxStepCells = 1.0;
constexpr double kMaxStepAngle = 0.05;

Eigen::Vector2d transformPoint(const Pose2D& pose, const Eigen::Vector2d& p)
{
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  return {pose.x + c * p.x() - s * p.y(), pose.y + s * p.x() + c * p.y()};
}
}  // namespace

ScanPoints toScanPoints(const RangeScan& scan, const Pose2D& sensor)
{
  ScanPoints points;
  points.sensor = sensor;
  const bool usable_limits = std::isfinite(scan.range_min) && std::isfinite(scan.range_max) &&
                             scan.range_max > scan.range_min;
  const bool usable_angles = std::isfinite(scan.angle_min) && std::isfinite(scan.angle_increment);
  points.hits.reserve(scan.ranges.size());
  for (std::size_t i = 0; i < scan.ranges.size(); ++i)
  {
    const double range = scan.ranges[i];
    const bool no_return = std::isinf(range) && range > 0.0;
    if (!usable_limits || !usable_angles ||
        (!no_return && !(range >= scan.range_min && range <= scan.range_max)))
    {
      ++points.invalid;  // NaN, -inf (REP 117: too close to tell), out of the limits
      continue;
    }
    const double angle = scan.angle_min + static_cast<double>(i) * scan.angle_increment;
    const Eigen::Vector2d local(std::cos(angle), std::sin(angle));
    const Eigen::Vector2d end =
        transformPoint(sensor, local * (no_return ? scan.range_max : range));
    (no_return ? points.clear : points.hits).push_back(end);
  }
  return points;
}

void ScanMatcherParams::validate() const
{
  requirePositive("max_residual", max_residual);
  requirePositive("huber_delta", huber_delta);
  requirePositive("inlier_distance", inlier_distance);
  requireAtLeast("max_iterations", max_iterations, 1);
  requirePositive("convergence", convergence);
  requirePositive("prior_linear_sigma", prior_linear_sigma);
  requirePositive("prior_angular_sigma", prior_angular_sigma);
  requirePositive("residual_sigma", residual_sigma);
  requireNonNegative("search_linear_window", search_linear_window);
  requireInRange("search_angular_window", search_angular_window, 0.0, M_PI);
  requirePositive("search_angular_step", search_angular_step);
  requirePositive("search_sigma", search_sigma);
  requireAtLeast("max_points", max_points, kMinMatchPoints);
}

ScanMatcher::ScanMatcher(const ScanMatcherParams& params) : params_(params)
{
  params_.validate();
}

void ScanMatcher::setField(const DistanceField& field)
{
  field_ = field;
  const OccupancyGrid& geometry = field_.geometry();
  score_.assign(static_cast<std::size_t>(geometry.width()) * geometry.height(), 0.0f);
  const double scale = 1.0 / (2.0 * params_.search_sigma * params_.search_sigma);
  for (int row = 0; row < geometry.height(); ++row)
    for (int col = 0; col < geometry.width(); ++col)
    {
      const double d = field_.cellValue(col, row);
      score_[row * geometry.width() + col] = static_cast<float>(std::exp(-d * d * scale));
    }
}

std::vector<Eigen::Vector2d> ScanMatcher::selectPoints(const ScanPoints& scan) const
{
  const std::size_t n = scan.hits.size();
  const std::size_t wanted = static_cast<std::size_t>(params_.max_points);
  if (n <= wanted)
    return scan.hits;
  std::vector<Eigen::Vector2d> points;
  points.reserve(wanted);
  for (std::size_t k = 0; k < wanted; ++k)
    points.push_back(scan.hits[k * n / wanted]);
  return points;
}

double ScanMatcher::quality(const ScanPoints& scan, const Pose2D& pose) const
{
  if (scan.hits.empty() || field_.empty())
    return 0.0;
  int inliers = 0;
  for (const Eigen::Vector2d& p : scan.hits)
  {
    const Eigen::Vector2d q = transformPoint(pose, p);
    inliers += std::abs(field_.value(q.x(), q.y())) <= params_.inlier_distance ? 1 : 0;
  }
  return static_cast<double>(inliers) / static_cast<double>(scan.hits.size());
}

MatchResult ScanMatcher::refine(const ScanPoints& scan, const Pose2D& seed) const
{
  return refinePoints(selectPoints(scan), seed);
}

MatchResult ScanMatcher::refinePoints(const std::vector<Eigen::Vector2d>& points,
                                      const Pose2D& seed) const
{
  MatchResult result;
  result.pose = seed;
  result.points = static_cast<int>(points.size());
  if (field_.empty())
  {
    result.error = "the map has no wall to match against";
    return result;
  }
  if (result.points < kMinMatchPoints)
  {
    result.error = "only " + std::to_string(result.points) + " usable returns (need " +
                   std::to_string(kMinMatchPoints) + ")";
    return result;
  }
  const double sigma2 = params_.residual_sigma * params_.residual_sigma;
  Eigen::Matrix3d prior = Eigen::Matrix3d::Zero();
  prior(0, 0) = prior(1, 1) = 1.0 / (params_.prior_linear_sigma * params_.prior_linear_sigma);
  prior(2, 2) = 1.0 / (params_.prior_angular_sigma * params_.prior_angular_sigma);
  const double max_step = kMaxStepCells * field_.geometry().resolution();

  // Normal equations of sum w r^2 / sigma^2 + prior, at a pose; also the statistics.
  auto linearise = [&](const Pose2D& pose, Eigen::Matrix3d& H, Eigen::Vector3d& g, int& inliers,
                       double& inlier_sq)
  {
    H.setZero();
    g.setZero();
    inliers = 0;
    inlier_sq = 0.0;
    const double c = std::cos(pose.theta), s = std::sin(pose.theta);
    for (const Eigen::Vector2d& p : points)
    {
      const Eigen::Vector2d q = transformPoint(pose, p);
      double dx = 0.0, dy = 0.0;
      const double r = field_.evaluate(q.x(), q.y(), dx, dy);
      const double a = std::abs(r);
      if (a <= params_.inlier_distance)
      {
        ++inliers;
        inlier_sq += r * r;
      }
      if (a >= params_.max_residual)
        continue;
      const double w = a <= params_.huber_delta ? 1.0 : params_.huber_delta / a;
      // d q / d theta = (-s px - c py, c px - s py)
      const Eigen::Vector3d J(dx, dy, dx * (-s * p.x() - c * p.y()) + dy * (c * p.x() - s * p.y()));
      H.noalias() += (w / sigma2) * J * J.transpose();
      g.noalias() += (w * r / sigma2) * J;
    }
  };

  Pose2D pose = seed;
  Eigen::Matrix3d H;
  Eigen::Vector3d g;
  int inliers = 0;
  double inlier_sq = 0.0;
  for (result.iterations = 0; result.iterations < params_.max_iterations;)
  {
    linearise(pose, H, g, inliers, inlier_sq);
    ++result.iterations;
    const Eigen::Vector3d offset(pose.x - seed.x, pose.y - seed.y,
                                 angleDifference(pose.theta, seed.theta));
    const Eigen::Matrix3d A = H + prior;
    const Eigen::Vector3d b = -(g + prior * offset);
    Eigen::Vector3d step = A.ldlt().solve(b);
    if (!step.allFinite())
      break;
    const double linear = std::hypot(step.x(), step.y());
    if (linear > max_step)
      step *= max_step / linear;
    if (std::abs(step.z()) > kMaxStepAngle)
      step *= kMaxStepAngle / std::abs(step.z());
    pose.x += step.x();
    pose.y += step.y();
    pose.theta = wrapAngle(pose.theta + step.z());
    if (std::hypot(step.x(), step.y()) < params_.convergence &&
        std::abs(step.z()) < params_.convergence)
      break;
  }
  linearise(pose, H, g, inliers, inlier_sq);
  result.pose = pose;
  result.quality = static_cast<double>(inliers) / static_cast<double>(points.size());
  result.rms_residual = inliers > 0 ? std::sqrt(inlier_sq / inliers) : 0.0;
  // H was built with the nominal residual sigma; rescale to the measured one (floored at it).
  const double measured = std::max(result.rms_residual, params_.residual_sigma);
  const double scale = measured * measured / sigma2;
  const Eigen::Matrix3d information = H / scale + prior;
  result.covariance = information.inverse();
  result.valid = result.covariance.allFinite();
  if (!result.valid)
    result.error = "singular information matrix";
  return result;
}

MatchResult ScanMatcher::search(const ScanPoints& scan, const Pose2D& seed) const
{
  return search(scan, seed, params_.search_linear_window, params_.search_angular_window);
}

MatchResult ScanMatcher::search(const ScanPoints& scan, const Pose2D& seed, double linear_window,
                                double angular_window) const
{
  const std::vector<Eigen::Vector2d> points = selectPoints(scan);
  if (field_.empty() || static_cast<int>(points.size()) < kMinMatchPoints)
    return refinePoints(points, seed);  // reports why
  const OccupancyGrid& geometry = field_.geometry();
  const int width = geometry.width(), height = geometry.height();
  const double resolution = geometry.resolution();
  const int cells = static_cast<int>(std::ceil(std::max(0.0, linear_window) / resolution));
  const int angles =
      static_cast<int>(std::ceil(std::max(0.0, angular_window) / params_.search_angular_step));
  const double ct = std::cos(geometry.origin().theta), st = std::sin(geometry.origin().theta);
  std::vector<int> cols(points.size()), rows(points.size());
  double best = -1.0;
  int best_k = 0, best_i = 0, best_j = 0;
  for (int k = -angles; k <= angles; ++k)
  {
    const Pose2D rotated{seed.x, seed.y, seed.theta + k * params_.search_angular_step};
    for (std::size_t n = 0; n < points.size(); ++n)
    {
      const Eigen::Vector2d q = transformPoint(rotated, points[n]);
      double gx = 0.0, gy = 0.0;
      geometry.worldToGrid(q.x(), q.y(), gx, gy);
      cols[n] = static_cast<int>(std::floor(gx));
      rows[n] = static_cast<int>(std::floor(gy));
    }
    for (int j = -cells; j <= cells; ++j)
      for (int i = -cells; i <= cells; ++i)
      {
        double sum = 0.0;
        for (std::size_t n = 0; n < points.size(); ++n)
        {
          const int col = cols[n] + i, row = rows[n] + j;
          if (col >= 0 && row >= 0 && col < width && row < height)
            sum += score_[row * width + col];
        }
        // Ties go to the pose nearest the seed.
        const double score = sum / points.size() - 1e-9 * (std::abs(i) + std::abs(j) + std::abs(k));
        if (score > best)
        {
          best = score;
          best_k = k;
          best_i = i;
          best_j = j;
        }
      }
  }
  const Pose2D start{seed.x + (ct * best_i - st * best_j) * resolution,
                     seed.y + (st * best_i + ct * best_j) * resolution,
                     wrapAngle(seed.theta + best_k * params_.search_angular_step)};
  MatchResult result = refinePoints(points, start);
  result.search_score = std::max(0.0, best);
  return result;
}

}  // namespace diff_drive_nav
