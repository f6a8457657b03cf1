/// \file
/// The one way a node reads its parameters (nav2's ParameterHandler is the model): a
/// ParameterReader reads each `~name` into a field of the node's Params struct, whose current
/// value (the struct's initialiser, equal to config/<node>.yaml) is the default, reads the
/// shared robot parameters (config/robot.yaml) once, and keeps "name=value" of every value read
/// for the node's one log line of its parameters:
///
///     ParameterReader reader(nh, private_nh);
///     reader.read("rate", params.rate, "Hz");
///     reader.readChoice("mode", params.mode, parseControlMode);
///     params.limits = TwistLimits::fromRobot(reader.robot());
///     params.validate();        // core: requirePositive, requireInRange, ... (core/validation.h)
///     reader.log(kLogName);     // "/controller: parameters: rate=50 Hz, mode=tracking, ..."
#pragma once

#include <ros/node_handle.h>

#include <algorithm>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "diff_drive_nav/core/robot_params.h"

namespace diff_drive_nav
{
/// Reads a parameter: the private ~name wins over the node-namespace name; neither -> fallback.
/// This is how the shared config/robot.yaml (loaded in the launch namespace) is read, with a
/// per-node override possible.
template <typename T>
T readParam(const ros::NodeHandle& nh, const ros::NodeHandle& private_nh, const std::string& name,
            const T& fallback)
{
  T value = fallback;
  if (!private_nh.getParam(name, value))
    nh.param(name, value, fallback);
  return value;
}

class ParameterReader
{
public:
  /// \param nh          The node's namespace (shared parameters: robot.yaml)
  /// \param private_nh  The node's private namespace (~name)
  ParameterReader(const ros::NodeHandle& nh, const ros::NodeHandle& private_nh);

  /// Reads ~name into value; absent, value keeps its current value (the default).
  /// \param unit  Printed after the value in the log line ("" for none)
  template <typename T>
  void read(const std::string& name, T& value, const std::string& unit = "")
  {
    private_nh_.param(name, value, T(value));
    note(name, value, unit);
  }

  /// Reads ~name as a number into an unsigned or narrow integer field (XmlRpc only has int):
  /// the value is clamped into [lowest, highest] of the field's type before the conversion, so
  /// the caller's validate() still names a value outside its rule.
  template <typename Int>
  void readInteger(const std::string& name, Int& value, const std::string& unit = "")
  {
    int read_value = static_cast<int>(value);
    private_nh_.param(name, read_value, read_value);
    const long long lowest = static_cast<long long>(std::numeric_limits<Int>::lowest());
    const long long highest = static_cast<long long>(std::numeric_limits<Int>::max());
    const long long clamped =
        std::min(std::max(static_cast<long long>(read_value), lowest), highest);
    value = static_cast<Int>(clamped);
    note(name, read_value, unit);
  }

  /// Reads ~name as the name of an enum value through its parse function (which throws
  /// std::invalid_argument naming the parameter and the choices); logged by toString(value).
  template <typename Enum, typename Parse>
  void readChoice(const std::string& name, Enum& value, Parse parse)
  {
    std::string text = toString(value);
    private_nh_.param(name, text, text);
    value = parse(text);
    note(name, text, "");
  }

  /// Reads a shared parameter: ~name wins over the node-namespace name (readParam).
  template <typename T>
  void readShared(const std::string& name, T& value, const std::string& unit = "")
  {
    value = readParam(nh_, private_nh_, name, value);
    note(name, value, unit);
  }

  /// The robot parameters (config/robot.yaml, CONTRACT.md), read with readShared and validated
  /// on the first call; later calls return the same values without reading again.
  /// \throws std::invalid_argument naming the parameter that breaks its rule
  const RobotParams& robot();

  /// Adds a value that is not read as one parameter (e.g. a derived one) to the log line.
  template <typename T>
  void note(const std::string& name, const T& value, const std::string& unit)
  {
    std::ostringstream text;
    text << std::boolalpha << name << "=";
    print(text, value);
    if (!unit.empty())
      text << " " << unit;
    entries_.push_back(text.str());
  }

  /// "name=value unit, ..." of every value read, in the order read.
  std::string summary() const;

  /// Logs the summary once: "<node name>: parameters: ..." (ROS_INFO_NAMED(log_name)).
  void log(const std::string& log_name) const;

private:
  template <typename T>
  static void print(std::ostream& out, const T& value)
  {
    out << value;
  }
  template <typename T>
  static void print(std::ostream& out, const std::vector<T>& values)
  {
    out << "[";
    for (std::size_t i = 0; i < values.size(); ++i)
      out << (i > 0 ? ", " : "") << values[i];
    out << "]";
  }

  ros::NodeHandle nh_, private_nh_;
  bool robot_read_ = false;
  RobotParams robot_;
  std::vector<std::string> entries_;
};

}  // namespace diff_drive_nav
