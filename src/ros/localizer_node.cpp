#include "diff_drive_nav/ros/localizer_node.h"

#include <geometry_msgs/TransformStamped.h>
#include <tf2/LinearMath/Transform.h>

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "diff_drive_nav/LocalizationState.h"
#include "diff_drive_nav/core/kinematics.h"
#include "diff_drive_nav/io/map_saver.h"
#include "diff_drive_nav/ros/conversions.h"
#include "diff_drive_nav/ros/logging.h"
#include "diff_drive_nav/ros/parameters.h"

namespace diff_drive_nav
{
namespace
{
constexpr char kLogName[] = "localizer";
/// No scan processed for this long: an error on /diagnostics [s].
constexpr double kScanSilence = 1.0;

/// a^-1 composed with nothing: the inverse of a planar pose.
Pose2D inversePose(const Pose2D& a)
{
  const double c = std::cos(a.theta), s = std::sin(a.theta);
  return {-(c * a.x + s * a.y), s * a.x - c * a.y, -a.theta};
}

}  // namespace

LocalizerParams loadLocalizerParams(ParameterReader& reader)
{
  LocalizerParams p;
  reader.readChoice("mode", p.mode, parseLocalizerMode);
  reader.read("x", p.initial_pose.x);
  reader.read("y", p.initial_pose.y);
  reader.read("theta", p.initial_pose.theta);
  reader.read("min_quality", p.min_quality);
  reader.read("lost_after", p.lost_after);
  reader.read("max_coast_distance", p.max_coast_distance, "m");
  reader.read("tracking_linear_window", p.tracking_linear_window);
  reader.read("tracking_angular_window", p.tracking_angular_window);
  reader.read("field_max_distance", p.field_max_distance);
  reader.read("occupied_threshold", p.occupied_threshold);
  reader.read("map_update_distance", p.map_update_distance);
  reader.read("map_update_angle", p.map_update_angle);
  reader.read("field_update_interval", p.field_update_interval);
  ScanMatcherParams& m = p.matcher;
  reader.read("max_residual", m.max_residual);
  reader.read("huber_delta", m.huber_delta);
  reader.read("inlier_distance", m.inlier_distance);
  reader.read("max_iterations", m.max_iterations);
  reader.read("convergence", m.convergence);
  reader.read("prior_linear_sigma", m.prior_linear_sigma);
  reader.read("prior_angular_sigma", m.prior_angular_sigma);
  reader.read("residual_sigma", m.residual_sigma);
  reader.read("search_linear_window", m.search_linear_window);
  reader.read("search_angular_window", m.search_angular_window);
  reader.read("search_angular_step", m.search_angular_step);
  reader.read("search_sigma", m.search_sigma);
  reader.read("max_points", m.max_points);
  LogOddsMapParams& map = p.map;
  reader.read("map_resolution", map.resolution);
  reader.read("map_initial_size", map.initial_size);
  reader.read("map_grow_margin", map.grow_margin);
  reader.read("map_max_size", map.max_size);
  reader.read("map_hit_log_odds", map.hit_log_odds);
  reader.read("map_miss_log_odds", map.miss_log_odds);
  reader.read("map_min_log_odds", map.min_log_odds);
  reader.read("map_max_log_odds", map.max_log_odds);
  reader.read("map_occupied_log_odds", map.occupied_log_odds);
  p.validate();
  return p;
}

LocalizerNodeParams loadLocalizerNodeParams(ParameterReader& reader)
{
  LocalizerNodeParams p;
  reader.read("map_frame", p.map_frame);
  reader.read("odom_frame", p.odom_frame);
  reader.read("base_frame", p.base_frame);
  reader.read("scan_topic", p.scan_topic);
  reader.read("map_topic", p.map_topic);
  reader.read("transform_tolerance", p.transform_tolerance);
  reader.read("odom_timeout", p.odom_timeout);
  reader.read("map_publish_period", p.map_publish_period);
  reader.read("map_file_base", p.map_file_base);
  p.validate();
  return p;
}

LocalizerNode::LocalizerNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh)
    : LocalizerNode(nh, private_nh, ParameterReader(nh, private_nh))
{
}

LocalizerNode::LocalizerNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh,
                             ParameterReader reader)
    : node_params_(loadLocalizerNodeParams(reader)),
      localizer_(loadLocalizerParams(reader)),
      tf_listener_(tf_buffer_)
{
  const LocalizerParams& p = localizer_.params();
  reader.log(kLogName);
  pose_pub_ = private_nh.advertise<geometry_msgs::PoseWithCovarianceStamped>("pose", 10);
  state_pub_ = private_nh.advertise<LocalizationState>("state", 10, true);
  if (p.mapping())
  {
    map_pub_ = nh.advertise<nav_msgs::OccupancyGrid>(node_params_.map_topic, 1, true);
    save_map_service_ = private_nh.advertiseService("save_map", &LocalizerNode::onSaveMap, this);
    map_timer_ = nh.createTimer(ros::Duration(node_params_.map_publish_period),
                                &LocalizerNode::onMapTimer, this);
  }
  else
    map_sub_ = nh.subscribe(node_params_.map_topic, 1, &LocalizerNode::onMap, this);
  initial_pose_sub_ = nh.subscribe("initialpose", 1, &LocalizerNode::onInitialPose, this);
  scan_sub_ = nh.subscribe(node_params_.scan_topic, 1, &LocalizerNode::onScan, this);
  diagnostics_.setHardwareID("none");
  diagnostics_.add("localization", this, &LocalizerNode::diagnose);
  diagnostics_timer_ =
      nh.createTimer(ros::Duration(1.0), [this](const ros::TimerEvent&) { diagnostics_.update(); });
}

void LocalizerNode::diagnose(diagnostic_updater::DiagnosticStatusWrapper& status)
{
  using diagnostic_msgs::DiagnosticStatus;
  const LocalizerState state = localizer_.state();
  const double silence = last_scan_.isZero() ? -1.0 : (ros::Time::now() - last_scan_).toSec();
  if (last_scan_.isZero() || silence > kScanSilence)
    status.summary(DiagnosticStatus::ERROR,
                   last_scan_.isZero() ? "no scan processed yet"
                                       : "no scan processed for " + std::to_string(silence) + " s");
  else if (state == LocalizerState::kLost)
    status.summary(DiagnosticStatus::ERROR, "lost: " + last_update_.problem);
  else if (state != LocalizerState::kTracking)
    status.summary(DiagnosticStatus::WARN, toString(state));
  else if (last_update_.coasted)
    status.summary(DiagnosticStatus::WARN, "tracking, " + last_update_.problem);
  else if (!last_update_.good)
    status.summary(DiagnosticStatus::WARN, "tracking, bad match: " + last_update_.problem);
  else
    status.summary(DiagnosticStatus::OK, "tracking");
  status.add("state", toString(state));
  status.add("mode", toString(localizer_.params().mode));
  status.add("quality", last_update_.match.quality);
  status.add("rms_residual [m]", last_update_.match.rms_residual);
  status.add("returns used", last_update_.match.points);
  status.add("ranges dropped", last_invalid_);
  status.add("seconds since the last scan", silence);
  status.add("x [m]", last_update_.pose.x);
  status.add("y [m]", last_update_.pose.y);
  status.add("theta [rad]", last_update_.pose.theta);
}

bool LocalizerNode::laserMount(const std::string& frame, Pose2D& mount)
{
  const auto known = mounts_.find(frame);
  if (known != mounts_.end())
  {
    mount = known->second;
    return true;
  }
  try
  {
    // The laser is fixed on the robot: its latest transform holds for every scan.
    mount = toPose2D(
        tf_buffer_.lookupTransform(node_params_.base_frame, frame, ros::Time(0)).transform);
  }
  catch (const tf2::TransformException& error)
  {
    ROS_WARN_THROTTLE_NAMED(kWarningPeriod, kLogName,
                            "%s: scan in frame '%s' ignored: no transform to %s (%s)", nodeName(),
                            frame.c_str(), node_params_.base_frame.c_str(), error.what());
    return false;
  }
  mounts_[frame] = mount;
  return true;
}

void LocalizerNode::onScan(const sensor_msgs::LaserScan::ConstPtr& msg)
{
  Pose2D mount;
  if (msg->header.frame_id.empty())
  {
    ROS_WARN_THROTTLE_NAMED(kWarningPeriod, kLogName, "%s: scan ignored: empty frame_id",
                            nodeName());
    return;
  }
  if (!laserMount(msg->header.frame_id, mount))
    return;
  Pose2D odom;
  try
  {
    std::string error;
    if (!tf_buffer_.canTransform(node_params_.odom_frame, node_params_.base_frame,
                                 msg->header.stamp, ros::Duration(node_params_.odom_timeout),
                                 &error))
      throw tf2::TransformException(error);
    odom = toPose2D(
        tf_buffer_
            .lookupTransform(node_params_.odom_frame, node_params_.base_frame, msg->header.stamp)
            .transform);
  }
  catch (const tf2::TransformException& error)
  {
    ROS_WARN_THROTTLE_NAMED(
        kWarningPeriod, kLogName,
        "%s: scan ignored: no odometry %s -> %s at its stamp %.3f within %.2f s "
        "(%s)",
        nodeName(), node_params_.odom_frame.c_str(), node_params_.base_frame.c_str(),
        msg->header.stamp.toSec(), node_params_.odom_timeout, error.what());
    return;
  }

  RangeScan scan;
  scan.angle_min = msg->angle_min;
  scan.angle_increment = msg->angle_increment;
  scan.range_min = msg->range_min;
  scan.range_max = msg->range_max;
  scan.ranges = msg->ranges;
  const ScanPoints points = toScanPoints(scan, mount);
  if (points.invalid > 0)
    ROS_WARN_THROTTLE_NAMED(kWarningPeriod, kLogName,
                            "%s: %d of %zu ranges dropped (NaN, -inf, outside [%g, %g] m or bad "
                            "angles)",
                            nodeName(), points.invalid, msg->ranges.size(), msg->range_min,
                            msg->range_max);

  const LocalizerState before = localizer_.state();
  const ros::WallTime start = ros::WallTime::now();
  LocalizerUpdate update;
  try
  {
    update = localizer_.process(points, odom, msg->header.stamp.toSec());
  }
  catch (const std::invalid_argument& error)
  {
    ROS_WARN_THROTTLE_NAMED(kWarningPeriod, kLogName, "%s: scan ignored: %s", nodeName(),
                            error.what());
    return;
  }
  const double match_time = (ros::WallTime::now() - start).toSec();
  last_update_ = update;
  last_scan_ = ros::Time::now();
  last_invalid_ = points.invalid;

  if (update.publish)
  {
    // map -> odom = (map -> base_link) * (odom -> base_link)^-1, so that tf's map -> base_link
    // is the matched pose.
    geometry_msgs::TransformStamped transform;
    transform.header.stamp = msg->header.stamp + ros::Duration(node_params_.transform_tolerance);
    transform.header.frame_id = node_params_.map_frame;
    transform.child_frame_id = node_params_.odom_frame;
    transform.transform = toTransformMsg(composePoses(update.pose, inversePose(odom)));
    tf_broadcaster_.sendTransform(transform);
  }
  if (update.state != LocalizerState::kWaitingForMap)
  {
    geometry_msgs::PoseWithCovarianceStamped pose;
    pose.header.stamp = msg->header.stamp;
    pose.header.frame_id = node_params_.map_frame;
    pose.pose.pose = toPoseMsg(update.pose);
    const int index[3] = {0, 1, 5};  // x, y, yaw in the 6 x 6 row-major covariance
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        pose.pose.covariance[index[r] * 6 + index[c]] = update.covariance(r, c);
    pose_pub_.publish(pose);
  }
  LocalizationState state;
  state.header.stamp = msg->header.stamp;
  state.header.frame_id = node_params_.map_frame;
  state.state = toString(update.state);
  state.good = update.good;
  state.quality = update.match.quality;
  state.rms_residual = update.match.rms_residual;
  state.points = update.match.points;
  state.invalid_ranges = points.invalid;
  state.searched = update.searched;
  state.coasting = update.coasted;
  state.match_time = match_time;
  state.problem = update.problem;
  state_pub_.publish(state);
  if (update.map_changed)
  {
    map_dirty_ = true;
    if (localizer_.mapScans() == 1)
      publishMap();  // the first map at once, so the planner has something
  }
  report(update, before);
}

void LocalizerNode::report(const LocalizerUpdate& update, LocalizerState before)
{
  const Pose2D& pose = update.pose;
  if (update.state == LocalizerState::kWaitingForMap)
    ROS_WARN_THROTTLE_NAMED(kWarningPeriod, kLogName, "%s: no usable map on %s yet: not localising",
                            nodeName(), node_params_.map_topic.c_str());
  else if (update.state == LocalizerState::kLost && before != LocalizerState::kLost)
    ROS_WARN_NAMED(kLogName,
                   "%s: LOST: %d bad matches in a row (%s); map -> odom is no longer published "
                   "(the controller stops on the stale pose); searching around (%.2f, %.2f, %.2f), "
                   "or give a pose on /initialpose",
                   nodeName(), localizer_.params().lost_after, update.problem.c_str(), pose.x,
                   pose.y, pose.theta);
  else if (update.state == LocalizerState::kTracking && before != LocalizerState::kTracking)
    ROS_INFO_NAMED(kLogName, "%s: localised at (%.3f, %.3f, %.3f), quality %.2f", nodeName(),
                   pose.x, pose.y, pose.theta, update.match.quality);
  else if (update.coasted)
    ROS_WARN_THROTTLE_NAMED(kWarningPeriod, kLogName,
                            "%s: too few returns to match (%s): not a bad match", nodeName(),
                            update.problem.c_str());
  else if (!update.good && update.state == LocalizerState::kInitializing)
    ROS_WARN_THROTTLE_NAMED(
        kWarningPeriod, kLogName,
        "%s: no match around the initial pose (%s): give a pose on /initialpose", nodeName(),
        update.problem.c_str());
  else if (!update.good)
    ROS_WARN_THROTTLE_NAMED(kWarningPeriod, kLogName,
                            "%s: bad match (%s): dead-reckoning on odometry", nodeName(),
                            update.problem.c_str());
}

void LocalizerNode::onMap(const nav_msgs::OccupancyGrid::ConstPtr& msg)
{
  try
  {
    localizer_.setMap(fromMsg(*msg));
    ROS_INFO_NAMED(kLogName, "%s: localising on a %u x %u map at %g m/cell", nodeName(),
                   msg->info.width, msg->info.height, msg->info.resolution);
  }
  catch (const std::invalid_argument& error)
  {
    ROS_WARN_NAMED(kLogName, "%s: map on %s ignored: %s", nodeName(),
                   node_params_.map_topic.c_str(), error.what());
  }
}

void LocalizerNode::onInitialPose(const geometry_msgs::PoseWithCovarianceStamped::ConstPtr& msg)
{
  if (!msg->header.frame_id.empty() && msg->header.frame_id != node_params_.map_frame)
  {
    ROS_WARN_NAMED(kLogName, "%s: initial pose ignored: in frame '%s', not %s", nodeName(),
                   msg->header.frame_id.c_str(), node_params_.map_frame.c_str());
    return;
  }
  try
  {
    const Pose2D pose = toPose2D(msg->pose.pose);
    localizer_.setPose(pose);
    ROS_INFO_NAMED(kLogName, "%s: initial pose (%.3f, %.3f, %.3f): searching around it", nodeName(),
                   pose.x, pose.y, pose.theta);
  }
  catch (const std::invalid_argument& error)
  {
    ROS_WARN_NAMED(kLogName, "%s: initial pose ignored: %s", nodeName(), error.what());
  }
}

void LocalizerNode::publishMap()
{
  const OccupancyGrid grid = localizer_.builtMap();
  if (grid.data().empty())
    return;
  map_pub_.publish(toMsg(grid, node_params_.map_frame, ros::Time::now()));
  map_dirty_ = false;
}

void LocalizerNode::onMapTimer(const ros::TimerEvent& /*event*/)
{
  if (map_dirty_)
    publishMap();
}

bool LocalizerNode::onSaveMap(SaveMap::Request& request, SaveMap::Response& response)
{
  const std::string base = request.name.empty() ? node_params_.map_file_base : request.name;
  try
  {
    const OccupancyGrid grid = localizer_.builtMap();
    response.yaml_file = saveMapYaml(grid, base, localizer_.params().occupied_threshold);
    // /map then shows exactly what was saved.
    map_pub_.publish(toMsg(grid, node_params_.map_frame, ros::Time::now()));
    map_dirty_ = false;
    response.success = true;
    response.message = "saved " + response.yaml_file + " (" + std::to_string(grid.width()) + " x " +
                       std::to_string(grid.height()) + " cells)";
    ROS_INFO_NAMED(kLogName, "%s: %s", nodeName(), response.message.c_str());
  }
  catch (const std::exception& error)
  {
    response.success = false;
    response.message = error.what();
    ROS_WARN_NAMED(kLogName, "%s: save_map: %s", nodeName(), error.what());
  }
  return true;
}

}  // namespace diff_drive_nav
