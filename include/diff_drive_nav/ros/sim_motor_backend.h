/// \file
/// The motor driver's simulator backend: motor commands out on /wheel_cmd, encoder samples in
/// from /wheel_states (CONTRACT.md).
#pragma once

#include <ros/ros.h>
#include <sensor_msgs/JointState.h>

#include <cstdint>
#include <string>
#include <vector>

#include "diff_drive_nav/core/motor_backend.h"

namespace diff_drive_nav
{
class SimMotorBackend : public MotorBackend
{
public:
  /// \param nh           Namespace of the wheel_cmd and wheel_states topics
  /// \param right_joint  Name of the right wheel joint in /wheel_states
  /// \param left_joint   Name of the left wheel joint
  SimMotorBackend(ros::NodeHandle& nh, const std::string& right_joint,
                  const std::string& left_joint);

  void command(const WheelVoltages& voltages) override;
  void takeSamples(std::vector<EncoderSample>& samples) override;
  std::string status() const override;

private:
  void onWheelStates(const sensor_msgs::JointState::ConstPtr& msg);

  std::string right_joint_;
  std::string left_joint_;
  ros::Publisher wheel_cmd_pub_;
  ros::Subscriber wheel_states_sub_;
  std::vector<EncoderSample> pending_;
  EncoderSample last_;
  bool has_last_ = false;
  std::uint64_t received_ = 0;
  std::uint64_t rejected_ = 0;
};

}  // namespace diff_drive_nav
