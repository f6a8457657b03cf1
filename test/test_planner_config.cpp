// config/prm_planner.yaml and config/map_publisher.yaml hold the structs' defaults, so a node
// started without the file behaves the same; and the node parameters reject bad values.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "expect_rejected.h"

#include <string>

#include "diff_drive_nav/io/map_loader.h"
#include "diff_drive_nav/planning/prm_planner.h"

namespace diff_drive_nav
{
namespace
{
constexpr double kExact = 1e-12;

YAML::Node loadConfig(const std::string& name)
{
  return YAML::LoadFile(std::string(PACKAGE_SOURCE_DIR) + "/config/" + name);
}

TEST(PlannerConfig, PrmPlannerYamlHoldsTheStructDefaults)
{
  const YAML::Node yaml = loadConfig("prm_planner.yaml");
  const PrmParams prm;
  EXPECT_EQ(yaml["num_samples"].as<int>(), prm.num_samples);
  EXPECT_EQ(yaml["max_samples"].as<int>(), prm.max_samples);
  EXPECT_EQ(yaml["max_neighbors"].as<int>(), prm.max_neighbors);
  EXPECT_NEAR(yaml["connection_radius"].as<double>(), prm.connection_radius, kExact);
  EXPECT_EQ(yaml["seed"].as<int>(), prm.seed);
  EXPECT_EQ(yaml["simplify_path"].as<bool>(), prm.simplify_path);
  EXPECT_EQ(yaml["max_simplify_rounds"].as<int>(), prm.max_simplify_rounds);
  const InflationParams inflation;
  EXPECT_EQ(yaml["allow_unknown"].as<bool>(), inflation.allow_unknown);
  EXPECT_EQ(yaml["occupied_threshold"].as<int>(), inflation.occupied_threshold);
  EXPECT_NEAR(yaml["safety_margin"].as<double>(), inflation.safety_margin, kExact);
  EXPECT_EQ(yaml["cover_cells"].as<bool>(), inflation.cover_cells);
  EXPECT_FALSE(yaml["robot_radius"]) << "robot_radius belongs to config/robot.yaml";
  const PrmPlannerNodeParams node;
  EXPECT_EQ(yaml["global_frame"].as<std::string>(), node.global_frame);
  EXPECT_EQ(yaml["robot_frame"].as<std::string>(), node.robot_frame);
  EXPECT_NEAR(yaml["transform_timeout"].as<double>(), node.transform_timeout, kExact);
  // Every key is one of the above: no setting the node ignores.
  EXPECT_EQ(yaml.size(), 14u);
}

TEST(PlannerConfig, InflationUsesTheSharedRobotRadius)
{
  const YAML::Node robot = loadConfig("robot.yaml");
  EXPECT_NEAR(robot["robot_radius"].as<double>(), InflationParams().robot_radius, kExact);
}

TEST(PlannerConfig, MapPublisherYamlHoldsTheStructDefaults)
{
  const YAML::Node yaml = loadConfig("map_publisher.yaml");
  EXPECT_EQ(yaml["frame_id"].as<std::string>(), MapPublisherParams().frame_id);
  EXPECT_FALSE(yaml["map_file"]) << "map_file has no default: the launch file sets it";
}

TEST(PrmPlannerNodeParams, RejectsBadValues)
{
  EXPECT_NO_THROW(PrmPlannerNodeParams().validate());
  PrmPlannerNodeParams params;
  params.global_frame = "";
  EXPECT_THROW(params.validate(), std::invalid_argument);
  params = PrmPlannerNodeParams();
  params.robot_frame = "";
  EXPECT_THROW(params.validate(), std::invalid_argument);
  params = PrmPlannerNodeParams();
  params.transform_timeout = 0.0;
  expectRejected(params, "transform_timeout");
}

}  // namespace
}  // namespace diff_drive_nav
