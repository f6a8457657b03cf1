#include "diff_drive_nav/io/robot_description.h"

#include <yaml-cpp/yaml.h>

#include <urdf_parser/urdf_parser.h>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace diff_drive_nav
{
std::string readTextFile(const std::string& path)
{
  std::ifstream file(path);
  if (!file)
    throw std::invalid_argument(path + ": cannot open the file");
  std::ostringstream content;
  content << file.rdbuf();
  return content.str();
}

namespace
{
/// Overwrites target with node[key] when the key is present.
void readOptionalNumber(const YAML::Node& node, const std::string& path, const std::string& key,
                        double& target)
{
  if (!node[key])
    return;
  try
  {
    target = node[key].as<double>();
  }
  catch (const YAML::Exception&)
  {
    throw std::invalid_argument(path + ": " + key + " is not a number");
  }
}
}  // namespace

RobotParams loadRobotParamsYaml(const std::string& path)
{
  YAML::Node root;
  try
  {
    root = YAML::Load(readTextFile(path));
  }
  catch (const YAML::Exception& error)
  {
    throw std::invalid_argument(path + ": not valid YAML: " + error.what());
  }
  if (!root.IsMap())
    throw std::invalid_argument(path + ": expected a mapping of parameter names to values");
  RobotParams params;
  readOptionalNumber(root, path, "wheel_radius", params.wheel_radius);
  readOptionalNumber(root, path, "wheel_separation", params.wheel_separation);
  readOptionalNumber(root, path, "robot_radius", params.robot_radius);
  readOptionalNumber(root, path, "max_linear_speed", params.max_linear_speed);
  readOptionalNumber(root, path, "max_angular_speed", params.max_angular_speed);
  readOptionalNumber(root, path, "max_wheel_speed", params.max_wheel_speed);
  try
  {
    params.validate();
  }
  catch (const std::invalid_argument& error)
  {
    throw std::invalid_argument(path + ": " + error.what());
  }
  return params;
}

namespace
{
/// The radius of the wheel on the given joint, and the joint's lateral offset.
void readWheel(const urdf::ModelInterface& model, const std::string& joint_name, double& radius,
               double& y)
{
  const urdf::JointConstSharedPtr joint = model.getJoint(joint_name);
  if (!joint)
    throw std::invalid_argument("URDF: joint " + joint_name + " is missing");
  if (joint->type != urdf::Joint::CONTINUOUS)
    throw std::invalid_argument("URDF: joint " + joint_name + " must be continuous");
  const urdf::LinkConstSharedPtr link = model.getLink(joint->child_link_name);
  if (!link || !link->collision || !link->collision->geometry ||
      link->collision->geometry->type != urdf::Geometry::CYLINDER)
    throw std::invalid_argument("URDF: the child link of " + joint_name +
                                " needs a cylinder collision geometry (the wheel)");
  radius = std::static_pointer_cast<const urdf::Cylinder>(link->collision->geometry)->radius;
  y = joint->parent_to_joint_origin_transform.position.y;
}

void requireAgreement(const std::string& what, double from_urdf, double from_params,
                      double tolerance)
{
  if (std::abs(from_urdf - from_params) > tolerance)
  {
    std::ostringstream message;
    message << what << ": the URDF says " << from_urdf << ", robot parameters say " << from_params;
    throw std::invalid_argument(message.str());
  }
}
}  // namespace

UrdfWheelLayout readUrdfWheelLayout(const std::string& urdf_xml)
{
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(urdf_xml);
  if (!model)
    throw std::invalid_argument("URDF: the document does not parse as a URDF robot");
  UrdfWheelLayout layout;
  readWheel(*model, kLeftWheelJoint, layout.left_wheel_radius, layout.left_wheel_y);
  readWheel(*model, kRightWheelJoint, layout.right_wheel_radius, layout.right_wheel_y);
  return layout;
}

Pose2D readUrdfJointPose(const std::string& urdf_xml, const std::string& joint_name)
{
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(urdf_xml);
  if (!model)
    throw std::invalid_argument("URDF: the document does not parse as a URDF robot");
  const urdf::JointConstSharedPtr joint = model->getJoint(joint_name);
  if (!joint)
    throw std::invalid_argument("URDF: joint " + joint_name + " is missing");
  const urdf::Pose& origin = joint->parent_to_joint_origin_transform;
  double roll = 0.0, pitch = 0.0, yaw = 0.0;
  origin.rotation.getRPY(roll, pitch, yaw);
  return {origin.position.x, origin.position.y, yaw};
}

void checkUrdfMatchesParams(const std::string& urdf_xml, const RobotParams& params,
                            double tolerance)
{
  const UrdfWheelLayout layout = readUrdfWheelLayout(urdf_xml);
  requireAgreement("wheel_radius (left wheel)", layout.left_wheel_radius, params.wheel_radius,
                   tolerance);
  requireAgreement("wheel_radius (right wheel)", layout.right_wheel_radius, params.wheel_radius,
                   tolerance);
  requireAgreement("wheel_separation", layout.wheelSeparation(), params.wheel_separation,
                   tolerance);
}

}  // namespace diff_drive_nav
