// config/localizer.yaml holds the initialisers of LocalizerParams and LocalizerNodeParams (a
// localizer started without its file behaves the same), key for key; and the node settings are
// validated.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "expect_rejected.h"

#include <map>
#include <stdexcept>
#include <string>

#include "diff_drive_nav/core/localizer.h"

namespace diff_drive_nav
{
namespace
{
TEST(LocalizerConfig, YamlHoldsTheStructDefaults)
{
  const YAML::Node yaml =
      YAML::LoadFile(std::string(PACKAGE_SOURCE_DIR) + "/config/localizer.yaml");
  const LocalizerParams p;
  const LocalizerNodeParams n;
  const ScanMatcherParams& m = p.matcher;
  const LogOddsMapParams& map = p.map;
  const std::map<std::string, double> numbers{
      {"x", p.initial_pose.x},
      {"y", p.initial_pose.y},
      {"theta", p.initial_pose.theta},
      {"transform_tolerance", n.transform_tolerance},
      {"odom_timeout", n.odom_timeout},
      {"min_quality", p.min_quality},
      {"lost_after", p.lost_after},
      {"max_coast_distance", p.max_coast_distance},
      {"inlier_distance", m.inlier_distance},
      {"tracking_linear_window", p.tracking_linear_window},
      {"tracking_angular_window", p.tracking_angular_window},
      {"field_max_distance", p.field_max_distance},
      {"max_residual", m.max_residual},
      {"huber_delta", m.huber_delta},
      {"max_iterations", m.max_iterations},
      {"convergence", m.convergence},
      {"prior_linear_sigma", m.prior_linear_sigma},
      {"prior_angular_sigma", m.prior_angular_sigma},
      {"residual_sigma", m.residual_sigma},
      {"max_points", m.max_points},
      {"search_linear_window", m.search_linear_window},
      {"search_angular_window", m.search_angular_window},
      {"search_angular_step", m.search_angular_step},
      {"search_sigma", m.search_sigma},
      {"occupied_threshold", p.occupied_threshold},
      {"map_resolution", map.resolution},
      {"map_initial_size", map.initial_size},
      {"map_grow_margin", map.grow_margin},
      {"map_max_size", map.max_size},
      {"map_hit_log_odds", map.hit_log_odds},
      {"map_miss_log_odds", map.miss_log_odds},
      {"map_min_log_odds", map.min_log_odds},
      {"map_max_log_odds", map.max_log_odds},
      {"map_occupied_log_odds", map.occupied_log_odds},
      {"map_update_distance", p.map_update_distance},
      {"map_update_angle", p.map_update_angle},
      {"field_update_interval", p.field_update_interval},
      {"map_publish_period", n.map_publish_period}};
  const std::map<std::string, std::string> strings{
      {"mode", toString(p.mode)},        {"map_frame", n.map_frame},   {"odom_frame", n.odom_frame},
      {"base_frame", n.base_frame},      {"scan_topic", n.scan_topic}, {"map_topic", n.map_topic},
      {"map_file_base", n.map_file_base}};
  EXPECT_EQ(yaml.size(), numbers.size() + strings.size()) << "keys differ from the structs'";
  for (const auto& [key, value] : numbers)
  {
    ASSERT_TRUE(yaml[key]) << "localizer.yaml lacks " << key;
    EXPECT_DOUBLE_EQ(yaml[key].as<double>(), value) << key;
  }
  for (const auto& [key, value] : strings)
  {
    ASSERT_TRUE(yaml[key]) << "localizer.yaml lacks " << key;
    EXPECT_EQ(yaml[key].as<std::string>(), value) << key;
  }
}

TEST(LocalizerConfig, NodeParamsRejectBadValuesNamingThem)
{
  auto rejects = [](void (*change)(LocalizerNodeParams&), const std::string& name)
  {
    LocalizerNodeParams params;
    change(params);
    expectRejected(params, name);
  };
  rejects([](LocalizerNodeParams& p) { p.scan_topic = ""; }, "scan_topic");
  rejects([](LocalizerNodeParams& p) { p.odom_frame = ""; }, "odom_frame");
  rejects([](LocalizerNodeParams& p) { p.odom_frame = "map"; },
          "odom_frame = 'map': must differ from map_frame");
  rejects([](LocalizerNodeParams& p) { p.base_frame = "map"; },
          "base_frame = 'map': must differ from map_frame");
  rejects([](LocalizerNodeParams& p) { p.base_frame = p.odom_frame; },
          "base_frame = 'odom': must differ from odom_frame");
  rejects([](LocalizerNodeParams& p) { p.transform_tolerance = -0.1; }, "transform_tolerance");
  rejects([](LocalizerNodeParams& p) { p.odom_timeout = 0.0; }, "odom_timeout");
  rejects([](LocalizerNodeParams& p) { p.map_publish_period = 0.0; }, "map_publish_period");
  EXPECT_NO_THROW(LocalizerNodeParams().validate());
}

}  // namespace
}  // namespace diff_drive_nav
