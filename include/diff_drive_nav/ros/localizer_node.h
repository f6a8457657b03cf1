/// \file
/// The scan-matching node (CONTRACT.md "Localisation", docs/localization.md): /scan and the
/// wheel odometry (tf odom -> base_link) in; tf map -> odom, ~pose and ~state out; on the known
/// /map (localize) or on the map it builds and publishes (mapping). All the logic is in
/// core/localizer.h; this class reads parameters, wires topics and checks the inputs.
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>

#include <map>
#include <string>

#include "diff_drive_nav/SaveMap.h"
#include "diff_drive_nav/core/localizer.h"
#include "diff_drive_nav/ros/parameters.h"

namespace diff_drive_nav
{
/// Reads the localiser's parameters (private names; defaults = the structs' initialisers).
/// \throws std::invalid_argument naming the parameter that is broken
LocalizerParams loadLocalizerParams(ParameterReader& reader);
/// \throws std::invalid_argument naming the parameter that is broken
LocalizerNodeParams loadLocalizerNodeParams(ParameterReader& reader);

class LocalizerNode
{
public:
  /// \throws std::invalid_argument on an invalid parameter
  LocalizerNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh);

private:
  LocalizerNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh, ParameterReader reader);
  void onScan(const sensor_msgs::LaserScan::ConstPtr& msg);
  void onMap(const nav_msgs::OccupancyGrid::ConstPtr& msg);
  void onInitialPose(const geometry_msgs::PoseWithCovarianceStamped::ConstPtr& msg);
  bool onSaveMap(SaveMap::Request& request, SaveMap::Response& response);
  void onMapTimer(const ros::TimerEvent& event);
  /// The laser's pose in the base frame (static: looked up once per frame id).
  bool laserMount(const std::string& frame, Pose2D& mount);
  void publishMap();
  void report(const LocalizerUpdate& update, LocalizerState before);
  /// /diagnostics: the state, the last match and the age of the last scan.
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& status);

  LocalizerNodeParams node_params_;
  Localizer localizer_;
  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  tf2_ros::TransformBroadcaster tf_broadcaster_;
  std::map<std::string, Pose2D> mounts_;
  ros::Subscriber scan_sub_, map_sub_, initial_pose_sub_;
  ros::Publisher pose_pub_, state_pub_, map_pub_;
  ros::ServiceServer save_map_service_;
  ros::Timer map_timer_;
  bool map_dirty_ = false;
  diagnostic_updater::Updater diagnostics_;
  ros::Timer diagnostics_timer_;
  LocalizerUpdate last_update_;  ///< Of the last scan processed
  ros::Time last_scan_;          ///< When the last scan was processed (0: none yet)
  int last_invalid_ = 0;
};

}  // namespace diff_drive_nav
