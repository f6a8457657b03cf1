// config/controller.yaml holds the initialisers of ControllerParams and ControllerNodeParams
// (a controller started without its file behaves the same), key for key; and the node settings
// are validated.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "expect_rejected.h"

#include <map>
#include <stdexcept>
#include <string>

#include "diff_drive_nav/core/motion_controller.h"
#include "diff_drive_nav/core/obstacle_guard.h"

namespace diff_drive_nav
{
namespace
{
constexpr double kTolerance = 1e-12;

TEST(ControllerConfig, YamlHoldsTheStructDefaults)
{
  const YAML::Node yaml =
      YAML::LoadFile(std::string(PACKAGE_SOURCE_DIR) + "/config/controller.yaml");
  const ControllerParams params;
  const ControllerNodeParams node;
  const ObstacleGuardParams guard;
  const std::map<std::string, double> numbers{
      {"obstacle_deceleration", guard.deceleration},
      {"obstacle_latency", guard.latency},
      {"obstacle_stop_distance", guard.stop_distance},
      {"obstacle_corridor_margin", guard.corridor_margin},
      {"obstacle_map_tolerance", guard.map_tolerance},
      {"obstacle_resume_distance", guard.resume_distance},
      {"obstacle_sample_time", guard.sample_time},
      {"occupied_threshold", guard.occupied_threshold},
      {"replan_timeout", guard.replan_timeout},
      {"scan_timeout", guard.scan_timeout},
      {"rate", node.rate},
      {"pose_timeout", node.pose_timeout},
      {"tick_offset", node.tick_offset},
      {"max_trajectory_age", node.max_trajectory_age},
      {"k_rho", params.point_to_point.k_rho},
      {"k_alpha", params.point_to_point.k_alpha},
      {"k_beta", params.point_to_point.k_beta},
      {"k_v", params.lyapunov.k_v},
      {"k_omega", params.lyapunov.k_omega},
      {"k1", params.tracking.k1},
      {"k3", params.tracking.k3},
      {"k4", params.tracking.k4},
      {"xy_tolerance", params.xy_tolerance},
      {"yaw_tolerance", params.yaw_tolerance},
      {"reverse_hysteresis", params.reverse_hysteresis},
      {"start_turn_threshold", params.start_turn_threshold},
      {"waypoint_tolerance", params.waypoint_tolerance},
      {"max_linear_acceleration", params.limits.acceleration.max_linear},
      {"max_angular_acceleration", params.limits.acceleration.max_angular}};
  const std::map<std::string, std::string> strings{{"mode", toString(params.mode)},
                                                   {"map_frame", node.map_frame},
                                                   {"odom_frame", node.odom_frame},
                                                   {"base_frame", node.base_frame}};
  ASSERT_TRUE(yaml["obstacle_check"]) << "controller.yaml lacks obstacle_check";
  EXPECT_EQ(yaml["obstacle_check"].as<bool>(), guard.enabled);
  EXPECT_EQ(yaml.size(), numbers.size() + strings.size() + 1) << "keys differ from the structs'";
  for (const auto& [name, value] : numbers)
  {
    ASSERT_TRUE(yaml[name]) << "controller.yaml lacks " << name;
    EXPECT_NEAR(yaml[name].as<double>(), value, kTolerance) << name;
  }
  for (const auto& [name, value] : strings)
  {
    ASSERT_TRUE(yaml[name]) << "controller.yaml lacks " << name;
    EXPECT_EQ(yaml[name].as<std::string>(), value) << name;
  }
}

TEST(ControllerNodeParams, RejectsBadRateTimeoutAndFrames)
{
  EXPECT_NO_THROW(ControllerNodeParams().validate());
  ControllerNodeParams params;
  params.rate = 0.0;
  expectRejected(params, "rate");
  params = ControllerNodeParams();
  params.pose_timeout = -1.0;
  expectRejected(params, "pose_timeout");
  params = ControllerNodeParams();
  params.tick_offset = 0.02;  // one period at 50 Hz
  expectRejected(params, "tick_offset");
  params.tick_offset = -0.001;
  expectRejected(params, "tick_offset");
  params = ControllerNodeParams();
  params.max_trajectory_age = 0.0;
  expectRejected(params, "max_trajectory_age");
  params = ControllerNodeParams();
  params.base_frame.clear();
  expectRejected(params, "base_frame");
}

}  // namespace
}  // namespace diff_drive_nav
