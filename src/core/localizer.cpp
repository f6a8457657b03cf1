#include "diff_drive_nav/core/localizer.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "diff_drive_nav/core/angles.h"
#include "diff_drive_nav/core/kinematics.h"
#include "diff_drive_nav/core/robot_params.h"
#include "diff_drive_nav/core/validation.h"

namespace diff_drive_nav
{
namespace
{
/// a^-1 * b: the pose b seen from the frame a.
Pose2D relativePose(const Pose2D& a, const Pose2D& b)
{
  const double c = std::cos(a.theta), s = std::sin(a.theta);
  const double dx = b.x - a.x, dy = b.y - a.y;
  return {c * dx + s * dy, -s * dx + c * dy, angleDifference(b.theta, a.theta)};
}
}  // namespace

std::string toString(LocalizerMode mode)
{
  return mode == LocalizerMode::kMapping ? "mapping" : "localize";
}

LocalizerMode parseLocalizerMode(const std::string& name)
{
  return parseChoice("mode", name, {LocalizerMode::kLocalize, LocalizerMode::kMapping});
}

void LocalizerParams::validate() const
{
  requireFinite("x, y, theta", initial_pose);
  requireInRange("min_quality", min_quality, 0.0, 1.0, Bound::kOpen, Bound::kClosed);
  requireAtLeast("lost_after", lost_after, 1);
  requirePositive("max_coast_distance", max_coast_distance);
  requireNonNegative("tracking_linear_window", tracking_linear_window);
  requireInRange("tracking_angular_window", tracking_angular_window, 0.0, M_PI);
  requirePositive("field_max_distance", field_max_distance);
  requireInRange("occupied_threshold", occupied_threshold, 1, 100);
  requireNonNegative("map_update_distance", map_update_distance);
  requireNonNegative("map_update_angle", map_update_angle);
  requireNonNegative("field_update_interval", field_update_interval);
  matcher.validate();
  requireAbove("field_max_distance", field_max_distance, matcher.max_residual, "max_residual");
  map.validate();
}

void LocalizerNodeParams::validate() const
{
  requireNonEmpty("map_frame", map_frame, "a frame");
  requireNonEmpty("odom_frame", odom_frame, "a frame");
  requireNonEmpty("base_frame", base_frame, "a frame");
  requireNonEmpty("scan_topic", scan_topic, "a topic");
  requireNonEmpty("map_topic", map_topic, "a topic");
  requireNonEmpty("map_file_base", map_file_base, "a file");
  // map -> odom -> base_frame: three frames, or the transform would be one of a frame to itself.
  requireDifferent("odom_frame", odom_frame, "map_frame", map_frame);
  requireDifferent("base_frame", base_frame, "map_frame", map_frame);
  requireDifferent("base_frame", base_frame, "odom_frame", odom_frame);
  requireNonNegative("transform_tolerance", transform_tolerance);
  requirePositive("odom_timeout", odom_timeout);
  requirePositive("map_publish_period", map_publish_period);
}

std::string toString(LocalizerState state)
{
  switch (state)
  {
    case LocalizerState::kWaitingForMap:
      return "waiting_for_map";
    case LocalizerState::kInitializing:
      return "initializing";
    case LocalizerState::kTracking:
      return "tracking";
    case LocalizerState::kLost:
      return "lost";
  }
  return "unknown";
}

Localizer::Localizer(const LocalizerParams& params)
    : params_(params), matcher_((params.validate(), params.matcher))
{
  pose_ = params_.initial_pose;
  if (params_.mapping())
  {
    map_ = std::make_unique<LogOddsMap>(params_.map);
    state_ = LocalizerState::kInitializing;
  }
  else
    state_ = LocalizerState::kWaitingForMap;
}

void Localizer::setMap(const OccupancyGrid& map)
{
  if (map.width() == 0 || map.height() == 0)
    throw std::invalid_argument("the map is empty (" + std::to_string(map.width()) + " x " +
                                std::to_string(map.height()) + " cells)");
  // A saved map's walls are the faces its laser saw, with unknown space behind: closed as the
  // mapping localizer's own matching grid is, not flat between two faces.
  const auto threshold = static_cast<std::int8_t>(params_.occupied_threshold);
  DistanceField field(closeFarSidesOfWalls(map, threshold, matchingDepth(map.resolution())),
                      threshold, params_.field_max_distance);
  if (field.empty())
    throw std::invalid_argument("the map has no wall cell (none >= occupied_threshold " +
                                std::to_string(params_.occupied_threshold) + ")");
  matcher_.setField(field);
  if (state_ == LocalizerState::kWaitingForMap)
    state_ = LocalizerState::kInitializing;
}

void Localizer::setPose(const Pose2D& pose)
{
  if (!isFinite(pose))
    throw std::invalid_argument("the pose is not finite");
  pose_ = pose;
  last_odom_.reset();
  bad_matches_ = 0;
  distance_since_good_match_ = 0.0;
  if (state_ != LocalizerState::kWaitingForMap)
    state_ = LocalizerState::kInitializing;
}

int Localizer::matchingDepth(double resolution) const
{
  // As deep as the returns are used (max_residual): a wall seen from one side is then that
  // thick to the field, and a return pushed up to half of it inside (12.5 cm by default, more
  // than the one-cell offsets this closes) is pulled out towards its seen face, not through to
  // a closed back. Deeper would lay unseen wall further into free space behind it.
  return std::max(1, static_cast<int>(std::ceil(params_.matcher.max_residual / resolution)));
}

void Localizer::rebuildField(double stamp)
{
  // The matching grid: the far side of a wall seen from one side is wall, not free.
  matcher_.setField(DistanceField(map_->toMatchingGrid(matchingDepth(params_.map.resolution)),
                                  static_cast<std::int8_t>(params_.occupied_threshold),
                                  params_.field_max_distance));
  field_dirty_ = false;
  field_stamp_ = stamp;
}

LocalizerUpdate Localizer::process(const ScanPoints& scan, const Pose2D& odom, double stamp)
{
  if (!isFinite(odom))
    throw std::invalid_argument("odometry pose is not finite");
  if (!std::isfinite(stamp))
    throw std::invalid_argument("scan stamp is not finite");
  LocalizerUpdate update;
  const Pose2D step = last_odom_ ? relativePose(*last_odom_, odom) : Pose2D{};
  const Pose2D prediction = composePoses(pose_, step);
  last_odom_ = odom;
  pose_ = prediction;
  distance_since_good_match_ += std::hypot(step.x, step.y);

  if (state_ == LocalizerState::kWaitingForMap)
  {
    update.state = state_;
    update.pose = pose_;
    update.problem = "no usable map yet";
    return update;
  }

  if (map_ && map_->empty())
  {
    // The first scan of a map: it defines the map around the given start.
    if (scan.hits.empty())
    {
      update.state = state_;
      update.pose = pose_;
      update.problem = "the first scan of the map has no return";
      return update;
    }
    map_->insert(scan, pose_);
    last_inserted_ = pose_;
    rebuildField(stamp);
    distance_since_good_match_ = 0.0;
    state_ = LocalizerState::kTracking;
    update.state = state_;
    update.good = update.publish = update.map_changed = true;
    update.pose = pose_;
    update.covariance = covariance_ = Eigen::Matrix3d::Identity() * 1e-6;
    update.match.valid = true;
    update.match.quality = 1.0;
    return update;
  }
  if (map_ && field_dirty_ && stamp - field_stamp_ >= params_.field_update_interval)
    rebuildField(stamp);
  if (static_cast<int>(scan.hits.size()) < kMinMatchPoints &&
      distance_since_good_match_ <= params_.max_coast_distance)
    return coast(scan, update);

  update.searched = state_ != LocalizerState::kTracking;
  update.match =
      update.searched ? matcher_.search(scan, prediction) : matcher_.refine(scan, prediction);
  update.good = update.match.valid && update.match.quality >= params_.min_quality;
  if (update.good)
  {
    pose_ = update.match.pose;
    covariance_ = update.match.covariance;
    bad_matches_ = 0;
    distance_since_good_match_ = 0.0;
    state_ = LocalizerState::kTracking;
  }
  else
  {
    update.problem = update.match.valid
                         ? "match quality " + std::to_string(update.match.quality) +
                               " < min_quality " + std::to_string(params_.min_quality)
                         : update.match.error;
    if (static_cast<int>(scan.hits.size()) < kMinMatchPoints)
      update.problem += " after " + std::to_string(distance_since_good_match_) +
                        " m on the odometry alone (max_coast_distance " +
                        std::to_string(params_.max_coast_distance) + " m)";
    ++bad_matches_;
    if (state_ == LocalizerState::kTracking && bad_matches_ >= params_.lost_after)
      state_ = LocalizerState::kLost;
  }

  if (update.good)
    addToMap(scan, update);
  return withState(std::move(update));
}

LocalizerUpdate Localizer::withState(LocalizerUpdate update) const
{
  update.state = state_;
  update.publish = state_ == LocalizerState::kTracking;
  update.pose = pose_;
  update.covariance = covariance_;
  return update;
}

void Localizer::addToMap(const ScanPoints& scan, LocalizerUpdate& update)
{
  if (!map_)
    return;
  const Pose2D moved = relativePose(*last_inserted_, pose_);
  if (std::hypot(moved.x, moved.y) < params_.map_update_distance &&
      std::abs(moved.theta) < params_.map_update_angle)
    return;
  map_->insert(scan, pose_);
  last_inserted_ = pose_;
  field_dirty_ = true;
  update.map_changed = true;
}

LocalizerUpdate Localizer::coast(const ScanPoints& scan, LocalizerUpdate update)
{
  // A scan that sees next to nothing within range (an open hall, a corridor's end beyond it)
  // cannot tell a right pose from a wrong one: it is no evidence of being lost. Counted as a bad
  // match, five such scans in a row declared a robot lost that only drove into the open. So the
  // pose stays the odometry's prediction (already in pose_) and the bad matches in a row stay
  // as they were (a kidnapped robot's real mismatches still add up across it).
  update.coasted = true;
  update.match.points = static_cast<int>(scan.hits.size());
  update.match.error = "only " + std::to_string(update.match.points) + " returns (need " +
                       std::to_string(kMinMatchPoints) + ")";
  update.problem = update.match.error + ": coasting on the odometry";
  update.searched = false;
  // Mapping, while tracking: the scan goes into the map at that prediction, the pose the
  // navigation uses meanwhile. Left out, what the laser sees while coasting (a wall coming into
  // range a few returns at a time, the free space of the open ground) never reached the map:
  // the next full scans then fell on walls the map did not hold, matched as bad, and a
  // localizer lost in ground it had never mapped could not find itself again (willow). Not
  // while lost or initialising: that prediction is known to be wrong or not matched yet.
  if (state_ == LocalizerState::kTracking)
    addToMap(scan, update);
  return withState(std::move(update));
}

OccupancyGrid Localizer::builtMap() const
{
  return map_ ? map_->toOccupancyGrid() : OccupancyGrid();
}

}  // namespace diff_drive_nav
