// The laser's mount is given twice, for different readers: the URDF's laser_joint (tf, rviz, the
// controller) and the simulator's laser_x, laser_y, laser_yaw (where it casts the rays from).
// They must agree.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <stdexcept>
#include <string>

#include "diff_drive_nav/io/robot_description.h"

namespace diff_drive_nav
{
namespace
{
constexpr double kExact = 1e-12;

TEST(LaserMount, UrdfJointEqualsTheSimulatorsLaserPose)
{
  const std::string package = PACKAGE_SOURCE_DIR;
  const Pose2D joint =
      readUrdfJointPose(readTextFile(package + "/urdf/diff_drive_robot.urdf"), "laser_joint");
  const YAML::Node simulator = YAML::LoadFile(package + "/config/simulator.yaml");
  EXPECT_NEAR(joint.x, simulator["laser_x"].as<double>(), kExact);
  EXPECT_NEAR(joint.y, simulator["laser_y"].as<double>(), kExact);
  EXPECT_NEAR(joint.theta, simulator["laser_yaw"].as<double>(), kExact);
}

TEST(LaserMount, JointPoseOfATurnedJointAndAMissingOne)
{
  const std::string urdf = R"(<robot name="r"><link name="a"/><link name="b"/>
    <joint name="j" type="fixed"><parent link="a"/><child link="b"/>
    <origin xyz="0.3 -0.2 0.5" rpy="0 0 1.2"/></joint></robot>)";
  const Pose2D pose = readUrdfJointPose(urdf, "j");
  EXPECT_NEAR(pose.x, 0.3, kExact);
  EXPECT_NEAR(pose.y, -0.2, kExact);
  EXPECT_NEAR(pose.theta, 1.2, 1e-9);
  EXPECT_THROW(readUrdfJointPose(urdf, "laser_joint"), std::invalid_argument);
}

}  // namespace
}  // namespace diff_drive_nav
