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

namespace diff_drive_nav
{
namespace
{
/// Seconds between repeats of the same warning while a condition lasts.
constexpr double kWarningPeriod = 2.0;
/// No scan processed for this long: an error on /diagnostics [s].
constexpr double kScanSilence = 1.0;

/// a^-1 composed with nothing: the inverse of a planar pose.
Pose2D inversePose(const Pose2D& a)
{
  const double c = std::cos(a.theta), s = std::sin(a.theta);
  return {-(c * a.x + s * a.y), s * a.x - c * a.y, -a.theta};
}

std::string describe(const LocalizerParams& p, const LocalizerNodeParams& n)
{
  const ScanMatcherParams& m = p.matcher;
  std::ostringstream text;
  text << "mode=" << p.mode << ", start (" << p.initial_pose.x << ", " << p.initial_pose.y << ", "
       << p.initial_pose.theta << "), min_quality=" << p.min_quality
       << ", lost_after=" << p.lost_after << " scans, search window +-" << m.search_linear_window
       << " m +-" << m.search_angular_window << " rad, max_residual=" << m.max_residual
       << " m, inlier_distance=" << m.inlier_distance << " m, frames " << n.map_frame << " -> "
       << n.odom_frame << " -> " << n.base_frame << ", scan topic " << n.scan_topic
       << ", map topic " << n.map_topic << ", transform_tolerance=" << n.transform_tolerance
       << " s";
  if (p.mapping())
    text << ", map " << p.map.resolution << " m/cell from " << p.map.initial_size
         << " m, published every " << n.map_publish_period << " s";
  return text.str();
}
}  // namespace

LocalizerParams loadLocalizerParams(const ros::NodeHandle& private_nh)
{
  LocalizerParams p;
  private_nh.param("mode", p.mode, p.mode);
  private_nh.param("x", p.initial_pose.x, p.initial_pose.x);
  private_nh.param("y", p.initial_pose.y, p.initial_pose.y);
  private_nh.param("theta", p.initial_pose.theta, p.initial_pose.theta);
  private_nh.param("min_quality", p.min_quality, p.min_quality);
  private_nh.param("lost_after", p.lost_after, p.lost_after);
  private_nh.param("tracking_linear_window", p.tracking_linear_window, p.tracking_linear_window);
  private_nh.param("tracking_angular_window", p.tracking_angular_window, p.tracking_angular_window);
  private_nh.param("field_max_distance", p.field_max_distance, p.field_max_distance);
  private_nh.param("occupied_threshold", p.occupied_threshold, p.occupied_threshold);
  private_nh.param("map_update_distance", p.map_update_distance, p.map_update_distance);
  private_nh.param("map_update_angle", p.map_update_angle, p.map_update_angle);
  private_nh.param("field_update_interval", p.field_update_interval, p.field_update_interval);
  ScanMatcherParams& m = p.matcher;
  private_nh.param("max_residual", m.max_residual, m.max_residual);
  private_nh.param("huber_delta", m.huber_delta, m.huber_delta);
  private_nh.param("inlier_distance", m.inlier_distance, m.inlier_distance);
  private_nh.param("max_iterations", m.max_iterations, m.max_iterations);
  private_nh.param("convergence", m.convergence, m.convergence);
  private_nh.param("prior_linear_sigma", m.prior_linear_sigma, m.prior_linear_sigma);
  private_nh.param("prior_angular_sigma", m.prior_angular_sigma, m.prior_angular_sigma);
  private_nh.param("residual_sigma", m.residual_sigma, m.residual_sigma);
  private_nh.param("search_linear_window", m.search_linear_window, m.search_linear_window);
  private_nh.param("search_angular_window", m.search_angular_window, m.search_angular_window);
  private_nh.param("search_angular_step", m.search_angular_step, m.search_angular_step);
  private_nh.param("search_sigma", m.search_sigma, m.search_sigma);
  private_nh.param("max_points", m.max_points, m.max_points);
  LogOddsMapParams& map = p.map;
  private_nh.param("map_resolution", map.resolution, map.resolution);
  private_nh.param("map_initial_size", map.initial_size, map.initial_size);
  private_nh.param("map_grow_margin", map.grow_margin, map.grow_margin);
  private_nh.param("map_max_size", map.max_size, map.max_size);
  private_nh.param("map_hit_log_odds", map.hit_log_odds, map.hit_log_odds);
  private_nh.param("map_miss_log_odds", map.miss_log_odds, map.miss_log_odds);
  private_nh.param("map_min_log_odds", map.min_log_odds, map.min_log_odds);
  private_nh.param("map_max_log_odds", map.max_log_odds, map.max_log_odds);
  private_nh.param("map_occupied_log_odds", map.occupied_log_odds, map.occupied_log_odds);
  p.validate();
  return p;
}

LocalizerNodeParams loadLocalizerNodeParams(const ros::NodeHandle& private_nh)
{
  LocalizerNodeParams p;
  private_nh.param("map_frame", p.map_frame, p.map_frame);
  private_nh.param("odom_frame", p.odom_frame, p.odom_frame);
  private_nh.param("base_frame", p.base_frame, p.base_frame);
  private_nh.param("scan_topic", p.scan_topic, p.scan_topic);
  private_nh.param("map_topic", p.map_topic, p.map_topic);
  private_nh.param("transform_tolerance", p.transform_tolerance, p.transform_tolerance);
  private_nh.param("odom_timeout", p.odom_timeout, p.odom_timeout);
  private_nh.param("map_publish_period", p.map_publish_period, p.map_publish_period);
  private_nh.param("map_file_base", p.map_file_base, p.map_file_base);
  p.validate();
  return p;
}

LocalizerNode::LocalizerNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh)
    : node_params_(loadLocalizerNodeParams(private_nh)),
      localizer_(loadLocalizerParams(private_nh)),
      tf_listener_(tf_buffer_)
{
  const LocalizerParams& p = localizer_.params();
  ROS_INFO("%s: %s", ros::this_node::getName().c_str(), describe(p, node_params_).c_str());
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
  else if (!last_update_.good)
    status.summary(DiagnosticStatus::WARN, "tracking, bad match: " + last_update_.problem);
  else
    status.summary(DiagnosticStatus::OK, "tracking");
  status.add("state", toString(state));
  status.add("mode", localizer_.params().mode);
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
    ROS_WARN_THROTTLE(kWarningPeriod, "%s: scan in frame '%s' ignored: no transform to %s (%s)",
                      ros::this_node::getName().c_str(), frame.c_str(),
                      node_params_.base_frame.c_str(), error.what());
    return false;
  }
  mounts_[frame] = mount;
  return true;
}

void LocalizerNode::onScan(const sensor_msgs::LaserScan::ConstPtr& msg)
{
  const std::string& name = ros::this_node::getName();
  Pose2D mount;
  if (msg->header.frame_id.empty())
  {
    ROS_WARN_THROTTLE(kWarningPeriod, "%s: scan ignored: empty frame_id", name.c_str());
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
    ROS_WARN_THROTTLE(kWarningPeriod,
                      "%s: scan ignored: no odometry %s -> %s at its stamp %.3f within %.2f s "
                      "(%s)",
                      name.c_str(), node_params_.odom_frame.c_str(),
                      node_params_.base_frame.c_str(), msg->header.stamp.toSec(),
                      node_params_.odom_timeout, error.what());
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
    ROS_WARN_THROTTLE(kWarningPeriod,
                      "%s: %d of %zu ranges dropped (NaN, -inf, outside [%g, %g] m or bad "
                      "angles)",
                      name.c_str(), points.invalid, msg->ranges.size(), msg->range_min,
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
    ROS_WARN_THROTTLE(kWarningPeriod, "%s: scan ignored: %s", name.c_str(), error.what());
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
  const std::string& name = ros::this_node::getName();
  const Pose2D& pose = update.pose;
  if (update.state == LocalizerState::kWaitingForMap)
    ROS_WARN_THROTTLE(kWarningPeriod, "%s: no usable map on %s yet: not localising", name.c_str(),
                      node_params_.map_topic.c_str());
  else if (update.state == LocalizerState::kLost && before != LocalizerState::kLost)
    ROS_WARN(
        "%s: LOST: %d bad matches in a row (%s); map -> odom is no longer published "
        "(the controller stops on the stale pose); searching around (%.2f, %.2f, %.2f), "
        "or give a pose on /initialpose",
        name.c_str(), localizer_.params().lost_after, update.problem.c_str(), pose.x, pose.y,
        pose.theta);
  else if (update.state == LocalizerState::kTracking && before != LocalizerState::kTracking)
    ROS_INFO("%s: localised at (%.3f, %.3f, %.3f), quality %.2f", name.c_str(), pose.x, pose.y,
             pose.theta, update.match.quality);
  else if (!update.good && update.state == LocalizerState::kInitializing)
    ROS_WARN_THROTTLE(kWarningPeriod,
                      "%s: no match around the initial pose (%s): give a pose on /initialpose",
                      name.c_str(), update.problem.c_str());
  else if (!update.good)
    ROS_WARN_THROTTLE(kWarningPeriod, "%s: bad match (%s): dead-reckoning on odometry",
                      name.c_str(), update.problem.c_str());
}

void LocalizerNode::onMap(const nav_msgs::OccupancyGrid::ConstPtr& msg)
{
  try
  {
    localizer_.setMap(fromMsg(*msg));
    ROS_INFO("%s: localising on a %u x %u map at %g m/cell", ros::this_node::getName().c_str(),
             msg->info.width, msg->info.height, msg->info.resolution);
  }
  catch (const std::invalid_argument& error)
  {
    ROS_WARN("%s: map on %s ignored: %s", ros::this_node::getName().c_str(),
             node_params_.map_topic.c_str(), error.what());
  }
}

void LocalizerNode::onInitialPose(const geometry_msgs::PoseWithCovarianceStamped::ConstPtr& msg)
{
  const std::string& name = ros::this_node::getName();
  if (!msg->header.frame_id.empty() && msg->header.frame_id != node_params_.map_frame)
  {
    ROS_WARN("%s: initial pose ignored: in frame '%s', not %s", name.c_str(),
             msg->header.frame_id.c_str(), node_params_.map_frame.c_str());
    return;
  }
  try
  {
    const Pose2D pose = toPose2D(msg->pose.pose);
    localizer_.setPose(pose);
    ROS_INFO("%s: initial pose (%.3f, %.3f, %.3f): searching around it", name.c_str(), pose.x,
             pose.y, pose.theta);
  }
  catch (const std::invalid_argument& error)
  {
    ROS_WARN("%s: initial pose ignored: %s", name.c_str(), error.what());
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
    ROS_INFO("%s: %s", ros::this_node::getName().c_str(), response.message.c_str());
  }
  catch (const std::exception& error)
  {
    response.success = false;
    response.message = error.what();
    ROS_WARN("%s: save_map: %s", ros::this_node::getName().c_str(), error.what());
  }
  return true;
}

}  // namespace diff_drive_nav
