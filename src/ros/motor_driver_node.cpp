#include "diff_drive_nav/ros/motor_driver_node.h"

#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <sensor_msgs/JointState.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "diff_drive_nav/core/driver_health.h"
#include "diff_drive_nav/core/kinematics.h"
#include "diff_drive_nav/ros/conversions.h"
#include "diff_drive_nav/ros/logging.h"
#include "diff_drive_nav/ros/parameters.h"
#include "diff_drive_nav/ros/serial_motor_backend_factory.h"
#include "diff_drive_nav/ros/sim_motor_backend.h"

namespace diff_drive_nav
{
namespace
{
constexpr char kLogName[] = "motor_driver";

/// Reads a 6-element covariance diagonal into diagonal (kept when the parameter is absent).
void readDiagonal(ParameterReader& reader, const std::string& name, std::array<double, 6>& diagonal)
{
  std::vector<double> values(diagonal.begin(), diagonal.end());
  reader.read(name, values);
  if (values.size() != 6)
    throw std::invalid_argument(name + ": must list 6 values (x, y, z, roll, pitch, yaw)");
  std::copy(values.begin(), values.end(), diagonal.begin());
}

/// Reads the driver's parameters and validates them.
MotorDriverParams readMotorDriverParams(ParameterReader& reader)
{
  reader.robot();  // robot.yaml first: its errors are named before the driver's
  MotorDriverParams p;
  reader.readChoice("backend", p.backend, parseMotorDriverBackend);
  reader.read("rate", p.rate, "Hz");
  reader.read("cmd_timeout", p.cmd_timeout, "s");
  reader.read("encoder_timeout", p.encoder_timeout, "s");
  reader.read("kp", p.pi.kp, "V s/rad");
  reader.read("ki", p.pi.ki, "V/rad");
  reader.read("max_voltage", p.pi.output_limit, "V");
  reader.read("feed_forward", p.pi.feed_forward, "V s/rad");
  reader.read("max_linear_acceleration", p.acceleration.max_linear, "m/s^2");
  reader.read("max_angular_acceleration", p.acceleration.max_angular, "rad/s^2");
  reader.read("odom_frame", p.odom_frame);
  reader.read("base_frame", p.base_frame);
  reader.read("right_joint", p.right_joint);
  reader.read("left_joint", p.left_joint);
  reader.read("publish_tf", p.publish_tf);
  readDiagonal(reader, "pose_covariance_diagonal", p.pose_covariance);
  readDiagonal(reader, "twist_covariance_diagonal", p.twist_covariance);
  reader.read("port", p.port);
  reader.read("baud", p.baud, "bit/s");
  reader.read("ticks_per_revolution", p.ticks_per_revolution);
  reader.read("reconnect_period", p.reconnect_period, "s");
  p.validate();
  return p;
}

template <typename Covariance>
void fillDiagonal(Covariance& covariance, const std::array<double, 6>& diagonal)
{
  std::fill(covariance.begin(), covariance.end(), 0.0);
  for (std::size_t i = 0; i < 6; ++i)
    covariance[i * 7] = diagonal[i];
}
}  // namespace

MotorDriverNode::MotorDriverNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh)
    : MotorDriverNode(nh, private_nh, ParameterReader(nh, private_nh))
{
}

MotorDriverNode::MotorDriverNode(ros::NodeHandle& nh, ros::NodeHandle& /*private_nh*/,
                                 ParameterReader reader)
    : params_(readMotorDriverParams(reader)),  // robot.yaml first, then the driver's
      robot_(reader.robot()),
      odometry_(robot_.geometry()),
      watchdog_(params_.cmd_timeout)
{
  const MotorDriverParams& p = params_;
  controller_ = std::make_unique<WheelSpeedController>(robot_, p.pi, p.acceleration);
  if (!p.serial())
    backend_ = std::make_unique<SimMotorBackend>(nh, p.right_joint, p.left_joint);
  else
    backend_ = makeSerialMotorBackend(p, robot_.max_wheel_speed);

  reader.log(kLogName);

  odom_pub_ = nh.advertise<nav_msgs::Odometry>("odom", 10);
  joint_states_pub_ = nh.advertise<sensor_msgs::JointState>("joint_states", 10);
  cmd_vel_sub_ = nh.subscribe("cmd_vel", 10, &MotorDriverNode::onCmdVel, this,
                              ros::TransportHints().tcpNoDelay());
  // On multiples of the period (the controller's ticks fall between them): ros/grid_timer.h.
  timer_ = std::make_unique<GridTimer>(nh, 1.0 / p.rate, 0.0,
                                       [this](const ros::TimerEvent& event) { onTimer(event); });

  diagnostics_.setHardwareID(p.serial() ? p.port : "simulated motors");
  diagnostics_.add("motors and link", this, &MotorDriverNode::diagnose);
  last_report_ = ros::Time::now().toSec();
}

MotorDriverNode::~MotorDriverNode()
{
  if (backend_)
    backend_->command(WheelVoltages());  // leave the motors off
}

void MotorDriverNode::onCmdVel(const geometry_msgs::Twist::ConstPtr& msg)
{
  if (!isFinite(*msg))
  {
    ROS_WARN_THROTTLE_NAMED(kBadInputLogPeriod, kLogName, "%s: non-finite cmd_vel dropped",
                            nodeName());
    return;
  }
  command_ = toTwist2D(*msg);
  watchdog_.feed(ros::Time::now().toSec());
  last_cmd_vel_ = ros::Time::now().toSec();
  stopped_while_moving_ = false;
}

void MotorDriverNode::onTimer(const ros::TimerEvent&)
{
  const double now = ros::Time::now().toSec();
  const double period = 1.0 / params_.rate;
  const double dt = last_step_ > 0.0 ? std::clamp(now - last_step_, 0.0, 5.0 * period) : period;
  last_step_ = now;
  diagnostics_.update();  // publishes once per diagnostic_period (1 s)

  integrateSamples();
  if (!has_sample_ || now - last_sample_received_ > params_.encoder_timeout)
  {
    if (!has_sample_)
    {
      ROS_WARN_THROTTLE_NAMED(kSlowWarningPeriod, kLogName, "%s: waiting for encoder data (%s)",
                              nodeName(), backend_->status().c_str());
    }
    else
    {
      if (!encoder_lost_)
        ROS_ERROR_NAMED(kLogName, "%s: no encoder data for %g s: motors commanded to zero (%s)",
                        nodeName(), params_.encoder_timeout, backend_->status().c_str());
      encoder_lost_ = true;
      ROS_ERROR_THROTTLE_NAMED(kSlowWarningPeriod, kLogName, "%s: still no encoder data (%s)",
                               nodeName(), backend_->status().c_str());
    }
    stopMotors();
    return;
  }
  if (encoder_lost_)
  {
    ROS_INFO_NAMED(kLogName, "%s: encoder data is back", nodeName());
    encoder_lost_ = false;
  }

  Twist2D command = command_;
  if (watchdog_.expired(now))
  {
    if (watchdog_.justExpired(now))
    {
      ROS_WARN_THROTTLE_NAMED(kBadInputLogPeriod, kLogName, "%s: no cmd_vel for %g s: stopping",
                              nodeName(), params_.cmd_timeout);
      controller_->reset();  // set-points to zero at once, integrators cleared
      stopped_while_moving_ = command_.v != 0.0 || command_.omega != 0.0;
    }
    command = Twist2D();
  }
  const WheelVoltages voltages = controller_->update(command, last_sample_.velocity, dt);
  backend_->command(voltages);
  ++steps_since_report_;
  const double limit = params_.pi.output_limit * (1.0 - 1e-9);
  if (std::abs(voltages.right) >= limit || std::abs(voltages.left) >= limit)
    ++saturated_steps_;
  commanded_since_report_ |= command.v != 0.0 || command.omega != 0.0;
}

void MotorDriverNode::diagnose(diagnostic_updater::DiagnosticStatusWrapper& status)
{
  const double now = ros::Time::now().toSec();
  const double period = std::max(now - last_report_, 1e-3);
  DriverHealth health;
  health.has_encoder = has_sample_;
  health.encoder_age = now - last_sample_received_;
  health.encoder_rate = samples_since_report_ / period;
  health.watchdog_expired = watchdog_.expired(now);
  health.stopped_while_moving = stopped_while_moving_;
  health.command_age = now - last_cmd_vel_;
  health.saturated_share =
      steps_since_report_ > 0 ? static_cast<double>(saturated_steps_) / steps_since_report_ : 0.0;
  health.commanded = commanded_since_report_;
  health.link = backend_->status();
  DriverHealthLimits limits;
  limits.encoder_timeout = params_.encoder_timeout;
  const HealthReport report = assessDriver(health, limits);
  status.summary(static_cast<unsigned char>(report.level), report.message);
  status.add("link", health.link);
  status.add("encoder rate [Hz]", health.encoder_rate);
  status.add("encoder age [s]", has_sample_ ? health.encoder_age : -1.0);
  status.add("watchdog", health.watchdog_expired ? "expired: set-points held at zero" : "fed");
  status.add("PI saturated share", health.saturated_share);
  last_report_ = now;
  samples_since_report_ = steps_since_report_ = saturated_steps_ = 0;
  commanded_since_report_ = false;
}

void MotorDriverNode::integrateSamples()
{
  samples_.clear();
  backend_->takeSamples(samples_);
  if (samples_.empty())
    return;
  for (const EncoderSample& sample : samples_)
  {
    if (sample.restarted)
      odometry_.reset(odometry_.pose());  // keep the pose, take the new counts as reference
    odometry_.update(sample.position, has_sample_ ? sample.stamp - last_sample_.stamp : 0.0);
    last_sample_ = sample;
    has_sample_ = true;
  }
  last_sample_received_ = ros::Time::now().toSec();
  samples_since_report_ += static_cast<int>(samples_.size());
  publishOdometry(last_sample_);
}

void MotorDriverNode::publishOdometry(const EncoderSample& sample)
{
  const ros::Time stamp(sample.stamp);
  nav_msgs::Odometry odom;
  odom.header.stamp = stamp;
  odom.header.frame_id = params_.odom_frame;
  odom.child_frame_id = params_.base_frame;
  odom.pose.pose = toPoseMsg(odometry_.pose());
  // Body-frame twist from the measured wheel speeds (smoother than differenced ticks).
  odom.twist.twist = toTwistMsg(forwardKinematics(robot_.geometry(), sample.velocity));
  fillDiagonal(odom.pose.covariance, params_.pose_covariance);
  fillDiagonal(odom.twist.covariance, params_.twist_covariance);
  odom_pub_.publish(odom);

  if (params_.publish_tf)
  {
    geometry_msgs::TransformStamped transform;
    transform.header = odom.header;
    transform.child_frame_id = params_.base_frame;
    transform.transform = toTransformMsg(odometry_.pose());
    tf_broadcaster_.sendTransform(transform);
  }

  sensor_msgs::JointState joints;
  joints.header.stamp = stamp;
  joints.name = {params_.left_joint, params_.right_joint};
  joints.position = {sample.position.left, sample.position.right};
  joints.velocity = {sample.velocity.left, sample.velocity.right};
  joint_states_pub_.publish(joints);
}

void MotorDriverNode::stopMotors()
{
  controller_->reset();
  backend_->command(WheelVoltages());
}

}  // namespace diff_drive_nav
