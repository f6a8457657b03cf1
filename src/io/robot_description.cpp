#include "diff_drive_nav/io/robot_description.h"

#include <yaml-cpp/yaml.h>

#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>
#include <cmath>
#include <fstream>
#include <map>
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

/// The joints' parent and child links as urdfdom reads them (the first <parent> and <child> of
/// each <joint> of <robot>); joints without them are left to urdfdom, which refuses them.
std::map<std::string, std::string> parentOfEachChildLink(const std::string& urdf_xml)
{
  tinyxml2::XMLDocument document;
  std::map<std::string, std::string> parent_of;
  if (document.Parse(urdf_xml.c_str(), urdf_xml.size()) != tinyxml2::XML_SUCCESS)
    return parent_of;
  const tinyxml2::XMLElement* robot = document.FirstChildElement("robot");
  for (const tinyxml2::XMLElement* joint = robot ? robot->FirstChildElement("joint") : nullptr;
       joint; joint = joint->NextSiblingElement("joint"))
  {
    const tinyxml2::XMLElement* parent = joint->FirstChildElement("parent");
    const tinyxml2::XMLElement* child = joint->FirstChildElement("child");
    const char* parent_link = parent ? parent->Attribute("link") : nullptr;
    const char* child_link = child ? child->Attribute("link") : nullptr;
    if (!parent_link || !child_link)
      continue;
    const char* name = joint->Attribute("name");
    const std::string joint_name = name ? name : "(unnamed)";
    if (std::string(parent_link) == child_link)
      throw std::invalid_argument("URDF: joint " + joint_name + " has link " + child_link +
                                  " as both its parent and its child");
    if (!parent_of.emplace(child_link, parent_link).second)
      throw std::invalid_argument("URDF: link " + std::string(child_link) +
                                  " is the child of more than one joint");
  }
  return parent_of;
}

/// Refuses joints that do not form a tree of links before urdfdom sees them: urdfdom links
/// parents to children by shared pointers, so a loop of links is never freed (found by
/// fuzzing: a joint whose parent is its child leaked the whole model).
void requireTreeOfLinks(const std::string& urdf_xml)
{
  const std::map<std::string, std::string> parent_of = parentOfEachChildLink(urdf_xml);
  for (const auto& [link, first_parent] : parent_of)
  {
    // With one parent per link, a walk up that is longer than the number of joints is a loop.
    std::string at = first_parent;
    for (std::size_t steps = 0; steps <= parent_of.size(); ++steps)
    {
      const auto up = parent_of.find(at);
      if (up == parent_of.end())
        break;
      if (steps == parent_of.size() || up->second == link)
        throw std::invalid_argument("URDF: the joints make a loop through link " + link);
      at = up->second;
    }
  }
}

/// urdf::parseURDF on a tree of links (requireTreeOfLinks).
urdf::ModelInterfaceSharedPtr parseUrdfTree(const std::string& urdf_xml)
{
  requireTreeOfLinks(urdf_xml);
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(urdf_xml);
  if (!model)
    throw std::invalid_argument("URDF: the document does not parse as a URDF robot");
  return model;
}
}  // namespace

UrdfWheelLayout readUrdfWheelLayout(const std::string& urdf_xml)
{
  const urdf::ModelInterfaceSharedPtr model = parseUrdfTree(urdf_xml);
  UrdfWheelLayout layout;
  readWheel(*model, kLeftWheelJoint, layout.left_wheel_radius, layout.left_wheel_y);
  readWheel(*model, kRightWheelJoint, layout.right_wheel_radius, layout.right_wheel_y);
  return layout;
}

Pose2D readUrdfJointPose(const std::string& urdf_xml, const std::string& joint_name)
{
  const urdf::ModelInterfaceSharedPtr model = parseUrdfTree(urdf_xml);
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
