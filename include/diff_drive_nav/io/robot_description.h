/// \file
/// Reading the robot's parameters from config/robot.yaml and checking the URDF against them.
/// ROS-free (yaml-cpp, urdfdom): the CLI tools and the unit tests use it without a roscore.
#pragma once

#include <string>

#include "diff_drive_nav/core/robot_params.h"
#include "diff_drive_nav/core/types.h"

namespace diff_drive_nav
{
/// Loads a robot.yaml; keys it lacks keep RobotParams' defaults. The result is validated.
/// \param path  File path of the YAML
/// \throws std::invalid_argument naming the file and the key on an unreadable file, a key that
///         is not a number, or a value that breaks RobotParams::validate()
RobotParams loadRobotParamsYaml(const std::string& path);

/// What the URDF says about the wheels.
struct UrdfWheelLayout
{
  double left_wheel_radius = 0.0;   ///< Radius of the left wheel's collision cylinder [m]
  double right_wheel_radius = 0.0;  ///< Radius of the right wheel's collision cylinder [m]
  double left_wheel_y = 0.0;        ///< y of left_wheel_joint's origin in base_link [m]
  double right_wheel_y = 0.0;       ///< y of right_wheel_joint's origin in base_link [m]

  /// Distance between the wheel centres along y [m].
  double wheelSeparation() const { return left_wheel_y - right_wheel_y; }
};

/// Names of the wheel joints (CONTRACT.md).
constexpr const char* kLeftWheelJoint = "left_wheel_joint";
constexpr const char* kRightWheelJoint = "right_wheel_joint";

/// Parses a URDF and reads its wheel layout.
/// \param urdf_xml  The URDF document
/// \throws std::invalid_argument when the XML is no URDF, a wheel joint is missing or not
///         continuous, or a wheel link has no cylinder collision geometry (the message names it)
UrdfWheelLayout readUrdfWheelLayout(const std::string& urdf_xml);

/// Checks that the URDF's wheels agree with the parameters to within tolerance.
/// \param urdf_xml   The URDF document
/// \param params     The robot parameters
/// \param tolerance  Allowed difference of radius and separation [m]
/// \throws std::invalid_argument naming the parameter that disagrees, and both values
void checkUrdfMatchesParams(const std::string& urdf_xml, const RobotParams& params,
                            double tolerance = 1e-6);

/// The planar pose of a joint's origin in its parent link: x, y [m] and yaw [rad] (e.g. the
/// laser's mount, which the simulator's laser_x, laser_y, laser_yaw must repeat).
/// \throws std::invalid_argument when the XML is no URDF or has no such joint
Pose2D readUrdfJointPose(const std::string& urdf_xml, const std::string& joint_name);

/// Reads a whole text file. \throws std::invalid_argument naming the file when unreadable.
std::string readTextFile(const std::string& path);

}  // namespace diff_drive_nav
