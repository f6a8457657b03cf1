#include "diff_drive_nav/ros/sim_motor_backend.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "diff_drive_nav/WheelCmd.h"
#include "diff_drive_nav/ros/logging.h"

namespace diff_drive_nav
{
namespace
{
constexpr char kLogName[] = "motor_driver";

/// Samples kept between two control steps; older ones are dropped (only the odometry would
/// need them, and a backlog this long means the driver is stalled anyway).
constexpr std::size_t kMaxPending = 100;

/// Index of a joint in a JointState, or -1.
int jointIndex(const sensor_msgs::JointState& state, const std::string& name)
{
  const auto found = std::find(state.name.begin(), state.name.end(), name);
  return found == state.name.end() ? -1 : static_cast<int>(found - state.name.begin());
}
}  // namespace

SimMotorBackend::SimMotorBackend(ros::NodeHandle& nh, const std::string& right_joint,
                                 const std::string& left_joint)
    : right_joint_(right_joint), left_joint_(left_joint)
{
  wheel_cmd_pub_ = nh.advertise<WheelCmd>("wheel_cmd", 10);
  wheel_states_sub_ = nh.subscribe("wheel_states", 20, &SimMotorBackend::onWheelStates, this,
                                   ros::TransportHints().tcpNoDelay());
}

void SimMotorBackend::command(const WheelVoltages& voltages)
{
  WheelCmd msg;
  msg.header.stamp = ros::Time::now();
  msg.right = voltages.right;
  msg.left = voltages.left;
  wheel_cmd_pub_.publish(msg);
}

void SimMotorBackend::takeSamples(std::vector<EncoderSample>& samples)
{
  samples.insert(samples.end(), pending_.begin(), pending_.end());
  pending_.clear();
}

std::string SimMotorBackend::status() const
{
  std::ostringstream text;
  text << "sim backend: " << received_ << " wheel_states, " << rejected_ << " rejected";
  return text.str();
}

void SimMotorBackend::onWheelStates(const sensor_msgs::JointState::ConstPtr& msg)
{
  const int right = jointIndex(*msg, right_joint_);
  const int left = jointIndex(*msg, left_joint_);
  const std::size_t needed = static_cast<std::size_t>(std::max(right, left)) + 1;
  if (right < 0 || left < 0 || msg->position.size() < needed)
  {
    ++rejected_;
    ROS_WARN_THROTTLE_NAMED(kWarningPeriod, kLogName,
                            "%s: wheel_states without %s and %s positions dropped", nodeName(),
                            right_joint_.c_str(), left_joint_.c_str());
    return;
  }
  EncoderSample sample;
  sample.stamp = msg->header.stamp.isZero() ? ros::Time::now().toSec() : msg->header.stamp.toSec();
  sample.position = {msg->position[right], msg->position[left]};
  if (msg->velocity.size() >= needed)
  {
    sample.velocity = {msg->velocity[right], msg->velocity[left]};
  }
  else if (has_last_ && sample.stamp > last_.stamp)
  {
    // No velocities reported: differentiate the positions.
    const double dt = sample.stamp - last_.stamp;
    sample.velocity = {(sample.position.right - last_.position.right) / dt,
                       (sample.position.left - last_.position.left) / dt};
  }
  if (!std::isfinite(sample.position.right) || !std::isfinite(sample.position.left) ||
      !std::isfinite(sample.velocity.right) || !std::isfinite(sample.velocity.left))
  {
    ++rejected_;
    ROS_WARN_THROTTLE_NAMED(kWarningPeriod, kLogName, "%s: non-finite wheel_states dropped",
                            nodeName());
    return;
  }
  ++received_;
  last_ = sample;
  has_last_ = true;
  pending_.push_back(sample);
  if (pending_.size() > kMaxPending)
    pending_.erase(pending_.begin());
}

}  // namespace diff_drive_nav
