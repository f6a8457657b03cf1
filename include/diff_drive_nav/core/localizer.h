/// \file
/// Localisation and mapping from the laser, ROS-free (docs/localization.md): tracks the robot's
/// pose in the map by scan matching seeded with wheel odometry, on a known map (localize) or on
/// the map it builds from the scans (mapping), and says when it has lost the pose.
#pragma once

#include <Eigen/Core>

#include <memory>
#include <optional>
#include <string>

#include "diff_drive_nav/core/distance_field.h"
#include "diff_drive_nav/core/log_odds_map.h"
#include "diff_drive_nav/core/occupancy_grid.h"
#include "diff_drive_nav/core/scan_matcher.h"
#include "diff_drive_nav/core/types.h"

namespace diff_drive_nav
{
/// What the localiser localises on (~mode).
enum class LocalizerMode
{
  kLocalize,  ///< "localize": on the given /map
  kMapping    ///< "mapping": on the map it builds from the scans (and publishes as /map)
};

/// "localize" or "mapping".
std::string toString(LocalizerMode mode);

/// The inverse of toString(LocalizerMode).
/// \throws std::invalid_argument("mode = '<name>': must be one of localize, mapping")
LocalizerMode parseLocalizerMode(const std::string& name);

/// The localisation node's ROS-free parameters (config/localizer.yaml).
struct LocalizerParams
{
  LocalizerMode mode = LocalizerMode::kLocalize;  ///< ~mode
  Pose2D initial_pose;  ///< ~x [m], ~y [m], ~theta [rad]: the start in the map
  /// A match explaining fewer returns than this share is bad (the pose is dead-reckoned from
  /// odometry for that scan), in (0, 1].
  double min_quality = 0.5;
  /// This many bad matches in a row: lost (no map -> odom until a search finds the pose), >= 1.
  int lost_after = 5;
  /// A scan too sparse to match coasts on the odometry (LocalizerUpdate::coasted) only while
  /// the odometry has travelled less than this since the last good match [m], > 0; beyond, it
  /// counts as a bad match, so that a blinded laser cannot let the robot drive on odometry alone.
  double max_coast_distance = 2.0;
  /// Meant for a correlative search over this small window around the odometry's prediction
  /// before Gauss-Newton on every scan [m], [rad], >= 0. Validated but not used yet: tracking
  /// runs Gauss-Newton alone (docs/localization.md, "Every scan while tracking").
  double tracking_linear_window = 0.05;
  double tracking_angular_window = 0.1;
  /// Distance field clamp [m], > 0 (> the matcher's max_residual).
  double field_max_distance = 0.5;
  /// Cells of the given map >= this are walls, 1..100.
  int occupied_threshold = 65;
  /// Mapping: a scan is added to the map once the robot moved this far or turned this much
  /// since the last one added [m], [rad], >= 0.
  double map_update_distance = 0.05;
  double map_update_angle = 0.05;
  /// Mapping: the field matched against is rebuilt from the growing map at most this often
  /// [s], >= 0.
  double field_update_interval = 0.5;
  ScanMatcherParams matcher;
  LogOddsMapParams map;

  bool mapping() const { return mode == LocalizerMode::kMapping; }
  /// Throws std::invalid_argument naming the first parameter that breaks its rule.
  void validate() const;
};

/// The localisation node's own settings besides LocalizerParams (config/localizer.yaml): the
/// names navigation.launch sets for a robot of its own, and the timing of the outputs.
struct LocalizerNodeParams
{
  std::string map_frame = "map";
  std::string odom_frame = "odom";
  std::string base_frame = "base_link";
  std::string scan_topic = "scan";  ///< sensor_msgs/LaserScan in
  std::string map_topic = "map";    ///< localize: the map in; mapping: the built map out
  /// map -> odom is stamped this much after its scan, as amcl does, so that tf lookups at the
  /// current time find it between scans [s], >= 0.
  double transform_tolerance = 0.1;
  /// How long a scan waits for the odometry (odom -> base_link) at its stamp [s], > 0.
  double odom_timeout = 0.2;
  /// mapping: the built map is published at most this often [s], > 0.
  double map_publish_period = 2.0;
  /// ~save_map with an empty name writes <map_file_base>.yaml / .pgm (relative: to the node's
  /// working directory, ROS_HOME under roslaunch).
  std::string map_file_base = "map";

  /// Throws std::invalid_argument naming the first parameter that breaks its rule.
  void validate() const;
};

/// The localiser's state.
enum class LocalizerState
{
  kWaitingForMap,  ///< localize mode, no usable map yet
  kInitializing,   ///< a start or /initialpose given: the next scan searches around it
  kTracking,       ///< good matches: map -> odom is fresh
  kLost            ///< lost_after bad matches: map -> odom is not published; searching
};
std::string toString(LocalizerState state);

/// What one scan did.
struct LocalizerUpdate
{
  LocalizerState state = LocalizerState::kWaitingForMap;
  bool good = false;     ///< This scan matched (quality >= min_quality)
  bool publish = false;  ///< map -> odom from pose is valid (tracking)
  Pose2D pose;           ///< The base frame in the map [m, rad]
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();  ///< Of (x, y, theta)
  MatchResult match;         ///< The match (quality, residual, points, iterations)
  bool searched = false;     ///< A correlative search was run
  bool map_changed = false;  ///< mapping: the scan was added to the map
  /// The scan had fewer returns than kMinMatchPoints: no match was tried, the pose is the
  /// odometry's prediction. Not a bad match: it does not count towards lost_after; in mapping
  /// it is added to the map at that pose while tracking (not while lost or initialising).
  bool coasted = false;
  std::string problem;  ///< Why the scan did not match, when it did not
};

class Localizer
{
public:
  /// \throws std::invalid_argument when params.validate() does
  explicit Localizer(const LocalizerParams& params);

  const LocalizerParams& params() const { return params_; }
  LocalizerState state() const { return state_; }
  const Pose2D& pose() const { return pose_; }

  /// localize mode: the map to localise on (copied).
  /// \throws std::invalid_argument naming the problem when it has no cell or no wall (the
  ///         localiser keeps its previous map)
  void setMap(const OccupancyGrid& map);

  /// A new pose estimate (the start, rviz's 2D Pose Estimate): the next scan searches around it.
  void setPose(const Pose2D& pose);

  /// One scan, taken with odometry reading odom (odom -> base_link at the scan's stamp).
  /// \param stamp  Time of the scan [s] (only differences matter)
  /// \throws std::invalid_argument when odom or stamp is not finite
  LocalizerUpdate process(const ScanPoints& scan, const Pose2D& odom, double stamp);

  /// mapping: the map built so far (100 / 0 / -1); an empty grid before the first scan.
  OccupancyGrid builtMap() const;
  /// mapping: scans added to the map.
  int mapScans() const { return map_ ? map_->scans() : 0; }

private:
  void rebuildField(double stamp);
  /// The cells closed behind a wall seen from one side (closeFarSidesOfWalls) on a grid of
  /// this resolution [m].
  int matchingDepth(double resolution) const;
  /// The update of a scan with too few returns to match (see LocalizerUpdate::coasted).
  LocalizerUpdate coast(const ScanPoints& scan, LocalizerUpdate update);
  /// update with the localizer's state, pose and covariance after the scan.
  LocalizerUpdate withState(LocalizerUpdate update) const;
  /// mapping: adds the scan at pose_ once the robot moved map_update_distance or turned
  /// map_update_angle since the last scan added.
  void addToMap(const ScanPoints& scan, LocalizerUpdate& update);

  LocalizerParams params_;
  ScanMatcher matcher_;
  std::unique_ptr<LogOddsMap> map_;  ///< mapping mode only
  LocalizerState state_;
  Pose2D pose_;
  Eigen::Matrix3d covariance_ = Eigen::Matrix3d::Identity();
  std::optional<Pose2D> last_odom_;      ///< Odometry at the last scan
  std::optional<Pose2D> last_inserted_;  ///< mapping: pose of the last scan added
  int bad_matches_ = 0;
  double distance_since_good_match_ = 0.0;  ///< Odometry travel since the last good match [m]
  bool field_dirty_ = false;
  double field_stamp_ = 0.0;
};

}  // namespace diff_drive_nav
