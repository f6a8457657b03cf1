#include <gtest/gtest.h>

#include "expect_rejected.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "diff_drive_nav/io/robot_description.h"

namespace diff_drive_nav
{
namespace
{
const std::string kPackageDir = PACKAGE_SOURCE_DIR;
const std::string kRobotYaml = kPackageDir + "/config/robot.yaml";
const std::string kUrdf = kPackageDir + "/urdf/diff_drive_robot.urdf";

/// Writes text to a fresh temporary file and returns its path.
std::string writeTemporaryFile(const std::string& text)
{
  std::string path =
      (std::filesystem::temp_directory_path() / "diff_drive_nav_test_XXXXXX").string();
  const int fd = mkstemp(path.data());
  EXPECT_GE(fd, 0);
  std::ofstream(path) << text;
  close(fd);
  return path;
}

TEST(RobotYaml, PackageFileEqualsTheStructDefaults)
{
  // Each default lives in one place: the YAML and RobotParams' initialisers must agree.
  const RobotParams loaded = loadRobotParamsYaml(kRobotYaml);
  const RobotParams defaults;
  EXPECT_NEAR(loaded.wheel_radius, defaults.wheel_radius, 1e-12);
  EXPECT_NEAR(loaded.wheel_separation, defaults.wheel_separation, 1e-12);
  EXPECT_NEAR(loaded.robot_radius, defaults.robot_radius, 1e-12);
  EXPECT_NEAR(loaded.max_linear_speed, defaults.max_linear_speed, 1e-12);
  EXPECT_NEAR(loaded.max_angular_speed, defaults.max_angular_speed, 1e-12);
  EXPECT_NEAR(loaded.max_wheel_speed, defaults.max_wheel_speed, 1e-12);
}

TEST(RobotYaml, ContractDefaults)
{
  const RobotParams loaded = loadRobotParamsYaml(kRobotYaml);
  EXPECT_NEAR(loaded.wheel_radius, 0.05, 1e-12);
  EXPECT_NEAR(loaded.wheel_separation, 0.30, 1e-12);
  EXPECT_NEAR(loaded.robot_radius, 0.20, 1e-12);
  EXPECT_NEAR(loaded.max_linear_speed, 0.5, 1e-12);
}

TEST(RobotYaml, NonPositiveWheelRadiusIsRejectedWithFileAndName)
{
  const std::string path = writeTemporaryFile("wheel_radius: -0.05\nwheel_separation: 0.3\n");
  const std::string message = invalidArgumentMessage([&] { loadRobotParamsYaml(path); });
  EXPECT_NE(message.find(path), std::string::npos) << message;
  EXPECT_NE(message.find("wheel_radius"), std::string::npos) << message;
  std::remove(path.c_str());
}

TEST(RobotYaml, ZeroSeparationIsRejected)
{
  const std::string path = writeTemporaryFile("wheel_separation: 0\n");
  const std::string message = invalidArgumentMessage([&] { loadRobotParamsYaml(path); });
  EXPECT_NE(message.find("wheel_separation"), std::string::npos) << message;
  std::remove(path.c_str());
}

TEST(RobotYaml, NonNumericValueIsRejected)
{
  const std::string path = writeTemporaryFile("robot_radius: big\n");
  const std::string message = invalidArgumentMessage([&] { loadRobotParamsYaml(path); });
  EXPECT_NE(message.find("robot_radius is not a number"), std::string::npos) << message;
  std::remove(path.c_str());
}

TEST(RobotYaml, MissingFileIsRejected)
{
  const std::string message =
      invalidArgumentMessage([] { loadRobotParamsYaml("/nonexistent/robot.yaml"); });
  EXPECT_NE(message.find("/nonexistent/robot.yaml"), std::string::npos) << message;
}

TEST(Urdf, WheelsAgreeWithRobotYaml)
{
  const std::string urdf = readTextFile(kUrdf);
  const RobotParams params = loadRobotParamsYaml(kRobotYaml);
  const UrdfWheelLayout layout = readUrdfWheelLayout(urdf);
  EXPECT_NEAR(layout.left_wheel_radius, params.wheel_radius, 1e-9);
  EXPECT_NEAR(layout.right_wheel_radius, params.wheel_radius, 1e-9);
  EXPECT_NEAR(layout.wheelSeparation(), params.wheel_separation, 1e-9);
  EXPECT_GT(layout.left_wheel_y, 0.0);  // REP 103: y points left
  EXPECT_NO_THROW(checkUrdfMatchesParams(urdf, params));
}

TEST(Urdf, DisagreeingSeparationIsNamed)
{
  RobotParams params;
  params.wheel_separation = 0.35;
  const std::string urdf = readTextFile(kUrdf);
  const std::string message = invalidArgumentMessage([&] { checkUrdfMatchesParams(urdf, params); });
  EXPECT_NE(message.find("wheel_separation"), std::string::npos) << message;
}

/// The package URDF with one joint renamed, so that the wheel joint is missing.
std::string urdfWithRenamedJoint(const std::string& from, const std::string& to)
{
  std::string urdf = readTextFile(kUrdf);
  const std::string needle = "name=\"" + from + "\"";
  urdf.replace(urdf.find(needle), needle.size(), "name=\"" + to + "\"");
  return urdf;
}

TEST(Urdf, MissingWheelJointIsNamed)
{
  const std::string urdf = urdfWithRenamedJoint("left_wheel_joint", "some_joint");
  const std::string message = invalidArgumentMessage([&] { readUrdfWheelLayout(urdf); });
  EXPECT_NE(message.find("left_wheel_joint is missing"), std::string::npos) << message;
}

TEST(Urdf, FixedWheelJointIsRejected)
{
  std::string urdf = readTextFile(kUrdf);
  const std::string needle = "<joint name=\"right_wheel_joint\" type=\"continuous\">";
  urdf.replace(urdf.find(needle), needle.size(),
               "<joint name=\"right_wheel_joint\" type=\"fixed\">");
  const std::string message = invalidArgumentMessage([&] { readUrdfWheelLayout(urdf); });
  EXPECT_NE(message.find("right_wheel_joint must be continuous"), std::string::npos) << message;
}

TEST(Urdf, MalformedDocumentIsRejected)
{
  const std::string message = invalidArgumentMessage([] { readUrdfWheelLayout("<robot"); });
  EXPECT_NE(message.find("URDF"), std::string::npos) << message;
}

/// A robot of the given joints (parent, child) between links a, b and c.
std::string urdfOfJoints(const std::vector<std::pair<std::string, std::string>>& joints)
{
  std::string urdf = "<robot name=\"r\"><link name=\"a\"/><link name=\"b\"/><link name=\"c\"/>";
  for (std::size_t i = 0; i < joints.size(); ++i)
    urdf += "<joint name=\"j" + std::to_string(i) + "\" type=\"fixed\"><parent link=\"" +
            joints[i].first + "\"/><child link=\"" + joints[i].second + "\"/></joint>";
  return urdf + "</robot>";
}

// urdfdom links parents and children by shared pointers: a loop of links was never freed
// (LeakSanitizer, the robot_description fuzz harness). Such joints are refused before it.
TEST(Urdf, FuzzFoundJointWhoseParentIsItsChildIsRefused)
{
  const std::string urdf = urdfOfJoints({{"a", "b"}, {"b", "b"}});
  const std::string message = invalidArgumentMessage([&] { readUrdfWheelLayout(urdf); });
  EXPECT_NE(message.find("joint j1 has link b as both its parent and its child"), std::string::npos)
      << message;
  EXPECT_NE(invalidArgumentMessage([&] { readUrdfJointPose(urdf, "j0"); }).find("both"),
            std::string::npos);
}

TEST(Urdf, JointsInALoopAreRefused)
{
  const std::string message = invalidArgumentMessage(
      [&] {
        readUrdfJointPose(urdfOfJoints({{"c", "a"}, {"a", "b"}, {"b", "a"}}), "j0");
      });
  EXPECT_NE(message.find("is the child of more than one joint"), std::string::npos) << message;
  const std::string loop = invalidArgumentMessage(
      [&] {
        readUrdfJointPose(urdfOfJoints({{"a", "b"}, {"b", "c"}, {"c", "a"}}), "j0");
      });
  EXPECT_NE(loop.find("the joints make a loop through link"), std::string::npos) << loop;
}

TEST(Urdf, ATreeOfJointsStillParses)
{
  const Pose2D pose = readUrdfJointPose(urdfOfJoints({{"a", "b"}, {"a", "c"}}), "j1");
  EXPECT_EQ(pose.x, 0.0);
  EXPECT_EQ(pose.theta, 0.0);
}

}  // namespace
}  // namespace diff_drive_nav
