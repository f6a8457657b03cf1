// The simulator's and the motor driver's parameters (core/simulator_params.h,
// core/motor_driver_params.h): each rule rejects its parameter by name, the enums parse their
// names only, and config/<node>.yaml holds the structs' initialisers key for key.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "expect_rejected.h"

#include <cmath>
#include <limits>
#include <map>
#include <string>

#include "diff_drive_nav/core/motor_driver_params.h"
#include "diff_drive_nav/core/simulator_params.h"

namespace diff_drive_nav
{
namespace
{
constexpr double kTolerance = 1e-12;
const double kNan = std::numeric_limits<double>::quiet_NaN();

YAML::Node loadConfig(const std::string& name)
{
  return YAML::LoadFile(std::string(PACKAGE_SOURCE_DIR) + "/config/" + name);
}

void expectNumbers(const YAML::Node& yaml, const std::map<std::string, double>& numbers)
{
  for (const auto& [name, value] : numbers)
  {
    ASSERT_TRUE(yaml[name]) << "lacks " << name;
    EXPECT_NEAR(yaml[name].as<double>(), value, kTolerance) << name;
  }
}

void expectStrings(const YAML::Node& yaml, const std::map<std::string, std::string>& strings)
{
  for (const auto& [name, value] : strings)
  {
    ASSERT_TRUE(yaml[name]) << "lacks " << name;
    EXPECT_EQ(yaml[name].as<std::string>(), value) << name;
  }
}

/// Expects Params() changed by change to be rejected, naming needle.
template <typename Params, typename Change>
void expectChangeRejected(Change change, const std::string& needle)
{
  Params params;
  change(params);
  expectRejected(params, needle);
}

TEST(SimulatorParams, DefaultsAreValid)
{
  EXPECT_NO_THROW(SimulatorParams().validate());
}

TEST(SimulatorParams, ModeIsParsedByNameOnly)
{
  EXPECT_EQ(parseSimulatorMode("motors"), SimulatorMode::kMotors);
  EXPECT_EQ(parseSimulatorMode("ideal"), SimulatorMode::kIdeal);
  EXPECT_EQ(parseSimulatorMode("wheels"), SimulatorMode::kWheels);
  for (const SimulatorMode mode :
       {SimulatorMode::kMotors, SimulatorMode::kIdeal, SimulatorMode::kWheels})
    EXPECT_EQ(parseSimulatorMode(toString(mode)), mode);
  expectInvalidArgumentNaming([] { parseSimulatorMode("Ideal"); },
                              "mode = 'Ideal': must be one of motors, ideal, wheels");
  expectInvalidArgumentNaming([] { parseSimulatorMode(""); }, "mode = ''");
  SimulatorParams params;
  params.mode = SimulatorMode::kIdeal;
  EXPECT_TRUE(params.ideal());
  EXPECT_FALSE(params.wheels());
  params.mode = SimulatorMode::kWheels;
  EXPECT_TRUE(params.wheels());
  EXPECT_FALSE(params.ideal());
}

TEST(SimulatorParams, RejectsEachBadParameterByName)
{
  const auto rejects = [](auto change, const std::string& needle)
  { expectChangeRejected<SimulatorParams>(change, needle); };
  rejects([](SimulatorParams& p) { p.initial_pose.theta = kNan; }, "x, y, theta");
  rejects([](SimulatorParams& p) { p.physics_rate = 199.0; }, "physics_rate = 199: must be >= 200");
  rejects([](SimulatorParams& p) { p.wheel_state_rate = 0.0; }, "wheel_state_rate");
  rejects([](SimulatorParams& p) { p.wheel_state_rate = 500.0; },
          "wheel_state_rate = 500: must be <= physics_rate = 400");
  rejects([](SimulatorParams& p) { p.ground_truth_rate = -1.0; }, "ground_truth_rate");
  rejects([](SimulatorParams& p) { p.lockstep_lead = -0.01; }, "lockstep_lead");
  rejects([](SimulatorParams& p) { p.controller_lockstep_lead = -0.02; },
          "controller_lockstep_lead");
  rejects([](SimulatorParams& p) { p.trail_rate = 0.0; }, "trail_rate");
  rejects([](SimulatorParams& p) { p.trail_spacing = 0.0; }, "trail_spacing");
  rejects([](SimulatorParams& p) { p.trail_max_poses = 1; }, "trail_max_poses = 1: must be >= 2");
  rejects([](SimulatorParams& p) { p.real_time_factor = 0.0; }, "real_time_factor");
  rejects([](SimulatorParams& p) { p.wheel_cmd_timeout = 0.0; }, "wheel_cmd_timeout");
  rejects([](SimulatorParams& p) { p.cmd_timeout = kNan; }, "cmd_timeout");
  rejects([](SimulatorParams& p) { p.map_frame.clear(); }, "map_frame is empty: must name a frame");
  rejects([](SimulatorParams& p) { p.odom_frame.clear(); }, "odom_frame is empty");
  rejects([](SimulatorParams& p) { p.base_frame.clear(); }, "base_frame is empty");
  rejects([](SimulatorParams& p) { p.laser_frame.clear(); }, "laser_frame is empty");
  rejects([](SimulatorParams& p) { p.simulation.velocity_noise = -1.0; }, "velocity_noise");
  rejects([](SimulatorParams& p) { p.simulation.robot.wheel_radius = 0.0; }, "wheel_radius");
  rejects([](SimulatorParams& p) { p.laser.num_beams = 1; }, "laser_num_beams");
  rejects([](SimulatorParams& p) { p.laser.rate = 401.0; },
          "laser_rate = 401: must be <= physics_rate = 400");
  rejects([](SimulatorParams& p) { p.laser_mount.y = kNan; }, "laser_x, laser_y, laser_yaw");
  rejects([](SimulatorParams& p) { p.wheel_radius_error = 0.5; },
          "wheel_radius_error = 0.5: must be in (-0.5, 0.5)");
  rejects([](SimulatorParams& p) { p.wheel_separation_error = -0.5; }, "wheel_separation_error");
}

TEST(SimulatorParams, EdgesOfTheRulesAreAccepted)
{
  SimulatorParams params;
  params.physics_rate = 200.0;
  params.wheel_state_rate = 200.0;
  params.laser.rate = 200.0;
  params.trail_max_poses = 2;
  params.wheel_radius_error = 0.499;
  params.wheel_separation_error = -0.499;
  EXPECT_NO_THROW(params.validate());
}

TEST(SimulatorParams, YamlHoldsTheStructDefaults)
{
  const YAML::Node yaml = loadConfig("simulator.yaml");
  const SimulatorParams p;
  const SimulationParams& s = p.simulation;
  expectNumbers(yaml, {{"x", p.initial_pose.x},
                       {"y", p.initial_pose.y},
                       {"theta", p.initial_pose.theta},
                       {"physics_rate", p.physics_rate},
                       {"wheel_state_rate", p.wheel_state_rate},
                       {"ground_truth_rate", p.ground_truth_rate},
                       {"trail_rate", p.trail_rate},
                       {"trail_spacing", p.trail_spacing},
                       {"trail_max_poses", p.trail_max_poses},
                       {"real_time_factor", p.real_time_factor},
                       {"wheel_cmd_timeout", p.wheel_cmd_timeout},
                       {"cmd_timeout", p.cmd_timeout},
                       {"lockstep_lead", p.lockstep_lead},
                       {"controller_lockstep_lead", p.controller_lockstep_lead},
                       {"motor_gain", s.motor.gain},
                       {"motor_time_constant", s.motor.time_constant},
                       {"max_voltage", s.motor.max_voltage},
                       {"ticks_per_revolution", s.encoder.ticks_per_revolution},
                       {"encoder_noise", s.encoder.noise},
                       {"velocity_noise", s.velocity_noise},
                       {"seed", s.seed},
                       {"occupied_threshold", s.occupied_threshold},
                       {"laser_x", p.laser_mount.x},
                       {"laser_y", p.laser_mount.y},
                       {"laser_yaw", p.laser_mount.theta},
                       {"wheel_radius_error", p.wheel_radius_error},
                       {"wheel_separation_error", p.wheel_separation_error}});
  expectStrings(yaml, {{"mode", toString(p.mode)},
                       {"map_frame", p.map_frame},
                       {"odom_frame", p.odom_frame},
                       {"base_frame", p.base_frame},
                       {"laser_frame", p.laser_frame}});
  ASSERT_TRUE(yaml["publish_map_to_odom"]);
  EXPECT_EQ(yaml["publish_map_to_odom"].as<bool>(), p.publish_map_to_odom);
}

TEST(MotorDriverParams, DefaultsAreValid)
{
  EXPECT_NO_THROW(MotorDriverParams().validate());
}

TEST(MotorDriverParams, BackendIsParsedByNameOnly)
{
  EXPECT_EQ(parseMotorDriverBackend("sim"), MotorDriverBackend::kSim);
  EXPECT_EQ(parseMotorDriverBackend("serial"), MotorDriverBackend::kSerial);
  expectInvalidArgumentNaming([] { parseMotorDriverBackend("can"); },
                              "backend = 'can': must be one of sim, serial");
  MotorDriverParams params;
  EXPECT_FALSE(params.serial());
  params.backend = MotorDriverBackend::kSerial;
  EXPECT_TRUE(params.serial());
}

TEST(MotorDriverParams, RejectsEachBadParameterByName)
{
  const auto rejects = [](auto change, const std::string& needle)
  { expectChangeRejected<MotorDriverParams>(change, needle); };
  rejects([](MotorDriverParams& p) { p.rate = 0.0; }, "rate = 0: must be > 0");
  rejects([](MotorDriverParams& p) { p.cmd_timeout = -1.0; }, "cmd_timeout");
  rejects([](MotorDriverParams& p) { p.encoder_timeout = kNan; }, "encoder_timeout");
  rejects([](MotorDriverParams& p) { p.pi.kp = -1.0; }, "kp = -1");
  rejects([](MotorDriverParams& p) { p.acceleration.max_linear = -1.0; },
          "max_linear_acceleration");
  rejects([](MotorDriverParams& p) { p.odom_frame.clear(); }, "odom_frame is empty");
  rejects([](MotorDriverParams& p) { p.base_frame.clear(); }, "base_frame is empty");
  rejects([](MotorDriverParams& p) { p.right_joint.clear(); }, "right_joint is empty");
  rejects([](MotorDriverParams& p) { p.left_joint.clear(); }, "left_joint is empty");
  rejects([](MotorDriverParams& p) { p.pose_covariance[5] = -1.0; }, "pose_covariance_diagonal");
  rejects([](MotorDriverParams& p) { p.twist_covariance[0] = kNan; }, "twist_covariance_diagonal");
  rejects([](MotorDriverParams& p) { p.baud = 0; }, "baud = 0: must be > 0");
  rejects([](MotorDriverParams& p) { p.ticks_per_revolution = -4096; }, "ticks_per_revolution");
  rejects([](MotorDriverParams& p) { p.reconnect_period = 0.0; }, "reconnect_period");
}

TEST(MotorDriverParams, AnEmptyPortMattersOnlyToTheSerialBackend)
{
  MotorDriverParams params;
  params.port.clear();
  EXPECT_NO_THROW(params.validate());
  params.backend = MotorDriverBackend::kSerial;
  expectRejected(params, "port is empty: must name a serial device");
}

TEST(MotorDriverParams, YamlHoldsTheStructDefaults)
{
  const YAML::Node yaml = loadConfig("motor_driver.yaml");
  const MotorDriverParams p;
  expectNumbers(yaml, {{"rate", p.rate},
                       {"cmd_timeout", p.cmd_timeout},
                       {"encoder_timeout", p.encoder_timeout},
                       {"kp", p.pi.kp},
                       {"ki", p.pi.ki},
                       {"max_voltage", p.pi.output_limit},
                       {"feed_forward", p.pi.feed_forward},
                       {"max_linear_acceleration", p.acceleration.max_linear},
                       {"max_angular_acceleration", p.acceleration.max_angular},
                       {"baud", p.baud},
                       {"ticks_per_revolution", p.ticks_per_revolution},
                       {"reconnect_period", p.reconnect_period}});
  expectStrings(yaml, {{"backend", toString(p.backend)},
                       {"odom_frame", p.odom_frame},
                       {"base_frame", p.base_frame},
                       {"right_joint", p.right_joint},
                       {"left_joint", p.left_joint},
                       {"port", p.port}});
  ASSERT_TRUE(yaml["publish_tf"]);
  EXPECT_EQ(yaml["publish_tf"].as<bool>(), p.publish_tf);
  for (const auto& [name, diagonal] :
       {std::make_pair("pose_covariance_diagonal", p.pose_covariance),
        std::make_pair("twist_covariance_diagonal", p.twist_covariance)})
  {
    ASSERT_TRUE(yaml[name]) << name;
    ASSERT_EQ(yaml[name].size(), diagonal.size()) << name;
    for (std::size_t i = 0; i < diagonal.size(); ++i)
      EXPECT_NEAR(yaml[name][i].as<double>(), diagonal[i], kTolerance) << name << "[" << i << "]";
  }
}

}  // namespace
}  // namespace diff_drive_nav
