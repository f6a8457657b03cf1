// The defaults of config/teleop_keyboard.yaml and config/cmd_mux.yaml are the initialisers of
// the Params structs (a node started without its file behaves the same), key for key.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <map>
#include <string>

#include "diff_drive_nav/core/command_mux.h"
#include "diff_drive_nav/core/teleop_keys.h"

namespace diff_drive_nav
{
namespace
{
constexpr double kTolerance = 1e-12;

/// Expects the YAML file to hold exactly these keys with these values.
void expectDefaults(const std::string& file, const std::map<std::string, double>& defaults)
{
  const YAML::Node yaml = YAML::LoadFile(std::string(PACKAGE_SOURCE_DIR) + "/config/" + file);
  EXPECT_EQ(yaml.size(), defaults.size()) << file << ": keys differ from the struct's";
  for (const auto& [name, value] : defaults)
  {
    ASSERT_TRUE(yaml[name]) << file << " lacks " << name;
    EXPECT_NEAR(yaml[name].as<double>(), value, kTolerance) << file << ": " << name;
  }
}

TEST(TeleopConfig, TeleopKeyboardYamlHoldsTheStructDefaults)
{
  const TeleopKeyboardParams defaults;
  expectDefaults("teleop_keyboard.yaml", {{"linear_speed", defaults.linear_speed},
                                          {"angular_speed", defaults.angular_speed},
                                          {"linear_step", defaults.linear_step},
                                          {"angular_step", defaults.angular_step},
                                          {"rate", defaults.rate},
                                          {"key_timeout", defaults.key_timeout}});
}

TEST(TeleopConfig, CmdMuxYamlHoldsTheStructDefaults)
{
  const CommandMuxParams defaults;
  expectDefaults("cmd_mux.yaml", {{"teleop_timeout", defaults.teleop_timeout},
                                  {"autonomy_timeout", defaults.autonomy_timeout},
                                  {"rate", defaults.rate}});
}

}  // namespace
}  // namespace diff_drive_nav
