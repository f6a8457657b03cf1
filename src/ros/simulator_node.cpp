#include "diff_drive_nav/ros/simulator_node.h"

#include <geometry_msgs/TransformStamped.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/LaserScan.h>
#include <std_msgs/Bool.h>
#include <tf2/LinearMath/Transform.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "diff_drive_nav/core/angles.h"
#include "diff_drive_nav/core/kinematics.h"
#include "diff_drive_nav/io/robot_description.h"
#include "diff_drive_nav/ros/conversions.h"
#include "diff_drive_nav/ros/obstacle_markers.h"
#include "diff_drive_nav/ros/parameters.h"

namespace diff_drive_nav
{
namespace
{
/// How long the true-pose history reaches back (the driver's odometry is never older) [s].
constexpr double kHistorySeconds = 2.0;
/// Catch-up limit: physics steps done in one wall tick.
constexpr int kMaxStepsPerTick = 20;
/// Simulated time caught up after a stall; beyond it the backlog is dropped (StepPacer) [s].
constexpr double kMaxBacklog = 0.1;
/// Lockstep: wall time the clock waits for a wheel_cmd before it runs on without one [s].
constexpr double kLockstepWallTimeout = 0.25;

tf2::Transform toTf(const Pose2D& pose)
{
  tf2::Quaternion rotation;
  rotation.setRPY(0.0, 0.0, pose.theta);
  return tf2::Transform(rotation, tf2::Vector3(pose.x, pose.y, 0.0));
}

Pose2D fromTf(const tf2::Transform& transform)
{
  double roll = 0.0, pitch = 0.0, yaw = 0.0;
  transform.getBasis().getRPY(roll, pitch, yaw);
  return {transform.getOrigin().x(), transform.getOrigin().y(), wrapAngle(yaw)};
}

/// Every n-th physics step makes a publication at about the wanted rate.
int decimation(double physics_rate, double rate)
{
  return std::max(1, static_cast<int>(std::lround(physics_rate / rate)));
}

/// The ~laser_* parameters and the ~obstacles list.
void loadLaserParams(const ros::NodeHandle& private_nh, SimulatorParams& p)
{
  const SimulatorParams defaults;
  LaserScanParams& laser = p.laser;
  laser.fov = private_nh.param("laser_fov", defaults.laser.fov);
  laser.num_beams = private_nh.param("laser_num_beams", defaults.laser.num_beams);
  laser.range_min = private_nh.param("laser_range_min", defaults.laser.range_min);
  laser.range_max = private_nh.param("laser_range_max", defaults.laser.range_max);
  laser.range_noise = private_nh.param("laser_range_noise", defaults.laser.range_noise);
  laser.rate = private_nh.param("laser_rate", defaults.laser.rate);
  p.laser_mount.x = private_nh.param("laser_x", defaults.laser_mount.x);
  p.laser_mount.y = private_nh.param("laser_y", defaults.laser_mount.y);
  p.laser_mount.theta = private_nh.param("laser_yaw", defaults.laser_mount.theta);
  p.laser_frame = private_nh.param("laser_frame", defaults.laser_frame);
  XmlRpc::XmlRpcValue list;
  if (private_nh.getParam("obstacles", list))
    p.obstacles = obstaclesFromParam(list);
}
}  // namespace

void SimulatorParams::validate() const
{
  if (mode != "motors" && mode != "ideal" && mode != "wheels")
    throw std::invalid_argument("mode = " + mode + ": must be motors, ideal or wheels");
  if (!std::isfinite(initial_pose.x) || !std::isfinite(initial_pose.y) ||
      !std::isfinite(initial_pose.theta))
    throw std::invalid_argument("x, y, theta: must be finite");
  requirePositive("physics_rate", physics_rate);
  if (physics_rate < 200.0)
    throw std::invalid_argument("physics_rate = " + std::to_string(physics_rate) +
                                ": must be >= 200");
  requirePositive("wheel_state_rate", wheel_state_rate);
  if (wheel_state_rate > physics_rate)
    throw std::invalid_argument("wheel_state_rate: must be <= physics_rate");
  requirePositive("ground_truth_rate", ground_truth_rate);
  requirePositive("trail_rate", trail_rate);
  requirePositive("trail_spacing", trail_spacing);
  if (trail_max_poses < 2)
    throw std::invalid_argument("trail_max_poses: must be >= 2");
  requirePositive("real_time_factor", real_time_factor);
  requirePositive("wheel_cmd_timeout", wheel_cmd_timeout);
  requirePositive("cmd_timeout", cmd_timeout);
  requireNonNegative("lockstep_lead", lockstep_lead);
  simulation.validate();
  laser.validate();
  if (laser.rate > physics_rate)
    throw std::invalid_argument("laser_rate: must be <= physics_rate");
  if (!std::isfinite(laser_mount.x) || !std::isfinite(laser_mount.y) ||
      !std::isfinite(laser_mount.theta))
    throw std::invalid_argument("laser_x, laser_y, laser_yaw: must be finite");
  if (laser_frame.empty())
    throw std::invalid_argument("laser_frame = '': must name a frame");
  for (const Obstacle& obstacle : obstacles)
    obstacle.validate();
  if (!(std::abs(wheel_radius_error) < 0.5))
    throw std::invalid_argument("wheel_radius_error: must be in (-0.5, 0.5)");
  if (!(std::abs(wheel_separation_error) < 0.5))
    throw std::invalid_argument("wheel_separation_error: must be in (-0.5, 0.5)");
}

SimulatorNode::SimulatorNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh)
{
  const SimulatorParams defaults;
  SimulatorParams& p = params_;
  p.simulation.robot = loadRobotParams(nh, private_nh);
  p.mode = private_nh.param("mode", defaults.mode);
  p.initial_pose.x = private_nh.param("x", defaults.initial_pose.x);
  p.initial_pose.y = private_nh.param("y", defaults.initial_pose.y);
  p.initial_pose.theta = private_nh.param("theta", defaults.initial_pose.theta);
  p.physics_rate = private_nh.param("physics_rate", defaults.physics_rate);
  p.wheel_state_rate = private_nh.param("wheel_state_rate", defaults.wheel_state_rate);
  p.ground_truth_rate = private_nh.param("ground_truth_rate", defaults.ground_truth_rate);
  p.trail_rate = private_nh.param("trail_rate", defaults.trail_rate);
  p.trail_spacing = private_nh.param("trail_spacing", defaults.trail_spacing);
  p.trail_max_poses = private_nh.param("trail_max_poses", defaults.trail_max_poses);
  p.real_time_factor = private_nh.param("real_time_factor", defaults.real_time_factor);
  p.wheel_cmd_timeout = private_nh.param("wheel_cmd_timeout", defaults.wheel_cmd_timeout);
  p.cmd_timeout = private_nh.param("cmd_timeout", defaults.cmd_timeout);
  p.lockstep_lead = private_nh.param("lockstep_lead", defaults.lockstep_lead);
  p.map_frame = private_nh.param("map_frame", defaults.map_frame);
  p.odom_frame = private_nh.param("odom_frame", defaults.odom_frame);
  p.base_frame = private_nh.param("base_frame", defaults.base_frame);
  const SimulationParams& sd = defaults.simulation;
  SimulationParams& s = p.simulation;
  s.motor.gain = private_nh.param("motor_gain", sd.motor.gain);
  s.motor.time_constant = private_nh.param("motor_time_constant", sd.motor.time_constant);
  s.motor.max_voltage = private_nh.param("max_voltage", sd.motor.max_voltage);
  s.encoder.ticks_per_revolution =
      private_nh.param("ticks_per_revolution", sd.encoder.ticks_per_revolution);
  s.encoder.noise = private_nh.param("encoder_noise", sd.encoder.noise);
  s.velocity_noise = private_nh.param("velocity_noise", sd.velocity_noise);
  s.seed = static_cast<unsigned>(private_nh.param("seed", static_cast<int>(sd.seed)));
  s.occupied_threshold = static_cast<std::int8_t>(std::clamp(
      private_nh.param("occupied_threshold", static_cast<int>(sd.occupied_threshold)), -1, 127));
  loadLaserParams(private_nh, p);
  p.publish_map_to_odom = private_nh.param("publish_map_to_odom", defaults.publish_map_to_odom);
  p.wheel_radius_error = private_nh.param("wheel_radius_error", defaults.wheel_radius_error);
  p.wheel_separation_error =
      private_nh.param("wheel_separation_error", defaults.wheel_separation_error);
  p.validate();
  // The true robot differs from its calibration (robot.yaml, which the driver's odometry uses).
  s.robot.wheel_radius *= 1.0 + p.wheel_radius_error;
  s.robot.wheel_separation *= 1.0 + p.wheel_separation_error;

  use_sim_time_ = ros::Time::isSimTime() || nh.param("/use_sim_time", false);
  if (!use_sim_time_ && p.real_time_factor != 1.0)
  {
    ROS_WARN("%s: real_time_factor = %g needs use_sim_time; running in real time",
             ros::this_node::getName().c_str(), p.real_time_factor);
    p.real_time_factor = 1.0;
  }
  simulation_ = std::make_unique<DiffDriveSimulation>(p.simulation, p.initial_pose);
  dt_ = 1.0 / p.physics_rate;
  wheel_state_every_ = decimation(p.physics_rate, p.wheel_state_rate);
  ground_truth_every_ = decimation(p.physics_rate, p.ground_truth_rate);
  trail_every_ = decimation(p.physics_rate, p.trail_rate);
  scan_every_ = decimation(p.physics_rate, p.laser.rate);
  laser_ = std::make_unique<LaserScanner>(p.laser, s.seed);
  for (const Obstacle& obstacle : p.obstacles)
    simulation_->obstacles().add(obstacle);

  std::ostringstream log;
  log << "mode=" << p.mode << ", start (" << p.initial_pose.x << ", " << p.initial_pose.y << ", "
      << p.initial_pose.theta << "), physics " << p.physics_rate << " Hz, wheel_states "
      << p.physics_rate / wheel_state_every_ << " Hz, motor K=" << s.motor.gain
      << " rad/s/V tau=" << s.motor.time_constant << " s max " << s.motor.max_voltage
      << " V, encoder " << s.encoder.ticks_per_revolution << " ticks/rev noise " << s.encoder.noise
      << " rad/sqrt(rad), velocity_noise " << s.velocity_noise << " rad/s, seed " << s.seed << ", "
      << (use_sim_time_ ? "publishing /clock at real_time_factor " : "wall time, factor ")
      << p.real_time_factor << "; /scan in " << p.laser_frame << " at (" << p.laser_mount.x << ", "
      << p.laser_mount.y << ", " << p.laser_mount.theta << "): " << p.laser.num_beams
      << " beams over " << p.laser.fov << " rad, " << p.laser.range_min << "-" << p.laser.range_max
      << " m, noise " << p.laser.range_noise << " m, " << p.physics_rate / scan_every_ << " Hz; "
      << p.obstacles.size() << " unplanned obstacles; "
      << (p.publish_map_to_odom ? "publishing" : "NOT publishing (localisation does)")
      << " map -> odom; wheel radius error " << p.wheel_radius_error << ", separation error "
      << p.wheel_separation_error << "; true " << describe(s.robot);
  ROS_INFO("%s: %s", ros::this_node::getName().c_str(), log.str().c_str());

  if (use_sim_time_)
    clock_pub_ = nh.advertise<rosgraph_msgs::Clock>("/clock", 10);
  wheel_states_pub_ = nh.advertise<sensor_msgs::JointState>("wheel_states", 10);
  ground_truth_pub_ = private_nh.advertise<nav_msgs::Odometry>("ground_truth", 10);
  collision_pub_ = private_nh.advertise<std_msgs::Bool>("collision", 1, true);
  trail_pub_ = private_nh.advertise<nav_msgs::Path>("trail", 1, true);
  map_sub_ = nh.subscribe("map", 1, &SimulatorNode::onMap, this);
  scan_pub_ = nh.advertise<sensor_msgs::LaserScan>("scan", 1);
  obstacles_pub_ = private_nh.advertise<visualization_msgs::MarkerArray>("obstacles", 1, true);
  obstacle_updates_sub_ =
      private_nh.subscribe("obstacle_updates", 10, &SimulatorNode::onObstacleUpdates, this);
  if (p.ideal())
  {
    // No driver in this mode: the simulator publishes what it would (odom, joint states).
    cmd_vel_sub_ = nh.subscribe("cmd_vel", 10, &SimulatorNode::onCmdVel, this);
    odom_pub_ = nh.advertise<nav_msgs::Odometry>("odom", 10);
    joint_states_pub_ = nh.advertise<sensor_msgs::JointState>("joint_states", 10);
  }
  else
  {
    if (p.wheels())
      true_wheels_sub_ = nh.subscribe("true_wheel_states", 50, &SimulatorNode::onTrueWheels, this);
    else
      wheel_cmd_sub_ = nh.subscribe("wheel_cmd", 10, &SimulatorNode::onWheelCmd, this);
    odom_sub_ = nh.subscribe("odom", 10, &SimulatorNode::onOdom, this);
  }
  trail_.header.frame_id = p.map_frame;

  time_start_ = use_sim_time_ ? ros::Time(0) : ros::Time::now();
  time_ = time_start_;
  StepPacerParams pacing;
  pacing.dt = dt_;
  pacing.real_time_factor = p.real_time_factor;
  pacing.max_steps_per_tick = kMaxStepsPerTick;
  // Wall time: every stamp is compared with the wall clock, so a stall is caught up (0.1 s) or
  // skipped. Own /clock: everyone follows it, and a burst of catch-up steps would outrun the
  // nodes that react to it; a backlog beyond one tick's steps is dropped (the clock runs slow).
  pacing.max_backlog = use_sim_time_ ? 0.0 : kMaxBacklog;
  pacing.follow_wall_clock = !use_sim_time_;
  pacer_ = std::make_unique<StepPacer>(pacing, ros::WallTime::now().toSec());
  // Own /clock driving the motor driver: the clock waits for its commands (issue 14), so a
  // factor the machine cannot sustain runs slower with the same outcome.
  if (use_sim_time_ && !p.ideal() && !p.wheels() && p.lockstep_lead > 0.0)
  {
    LockstepGateParams lockstep;
    lockstep.max_lead = p.lockstep_lead;
    lockstep.wall_timeout = kLockstepWallTimeout;
    lockstep_ = std::make_unique<LockstepGate>(lockstep);
    ROS_INFO("%s: /clock in lockstep with wheel_cmd: at most %g s ahead of its stamp",
             ros::this_node::getName().c_str(), p.lockstep_lead);
  }
  history_.push_back({time_, simulation_->pose()});
  if (simulation_->collides(p.initial_pose))
    ROS_WARN("%s: the initial pose touches a wall", ros::this_node::getName().c_str());
  std_msgs::Bool collision;
  collision_pub_.publish(collision);
  publishObstacles();
  timer_ = nh.createWallTimer(ros::WallDuration(dt_ / p.real_time_factor),
                              &SimulatorNode::onWallTick, this);
}

void SimulatorNode::onWallTick(const ros::WallTimerEvent&)
{
  // StepPacer: late ticks are caught up; after a stall the clock skips (wall time) or slows
  // (own /clock) instead of lagging the wall clock for good (issue 19 D2).
  const PacerTick tick = pacer_->tick(ros::WallTime::now().toSec());
  if (tick.skipped > 0.0)
    ROS_WARN_THROTTLE(5.0,
                      "%s: stalled: skipped %.3f s of simulated time to stay on the wall clock",
                      ros::this_node::getName().c_str(), tick.skipped);
  const double wall_now = ros::WallTime::now().toSec();
  for (int i = 0; i < tick.steps; ++i)
  {
    if (lockstep_ && !lockstep_->allows(pacer_->time() + dt_, wall_now))
      break;  // the steps stay due; beyond one tick's worth the pacer drops them (runs slower)
    step();
  }
  if (lockstep_ && lockstep_->timeouts() > lockstep_timeouts_)
  {
    lockstep_timeouts_ = lockstep_->timeouts();
    ROS_WARN_THROTTLE(5.0, "%s: no wheel_cmd for %g s of wall time: the clock runs on without it",
                      ros::this_node::getName().c_str(), kLockstepWallTimeout);
  }
}

void SimulatorNode::step()
{
  ++total_steps_;
  const ros::Time previous = time_;
  time_ = time_start_ + ros::Duration(pacer_->advance());
  if (params_.ideal())
  {
    if (had_cmd_vel_ && (time_ - last_cmd_vel_).toSec() > params_.cmd_timeout)
      cmd_vel_ = Twist2D();
    simulation_->stepTwist(cmd_vel_, dt_);
  }
  else if (params_.wheels())
  {
    // The wheels' turn reported by the last true_wheel_states, spread evenly over the steps of
    // one message period (so the true twist stays smooth between messages), each share an arc
    // of the same curvature. After a gap in the messages, the whole gap's turn is one arc.
    const double dt = (time_ - previous).toSec();
    WheelSpeeds speeds;
    if (spread_steps_ > 0)
    {
      const double share = 1.0 / spread_steps_--;
      speeds = {pending_wheel_turn_.right * share / dt, pending_wheel_turn_.left * share / dt};
      pending_wheel_turn_.right *= 1.0 - share;
      pending_wheel_turn_.left *= 1.0 - share;
    }
    simulation_->stepTwist(forwardKinematics(params_.simulation.robot.geometry(), speeds), dt);
  }
  else
  {
    if (!wheel_cmd_timed_out_ && (time_ - last_wheel_cmd_).toSec() > params_.wheel_cmd_timeout)
    {
      wheel_cmd_timed_out_ = true;
      voltages_ = WheelVoltages();
      ROS_WARN("%s: no wheel_cmd for %g s, motors off", ros::this_node::getName().c_str(),
               params_.wheel_cmd_timeout);
    }
    simulation_->stepMotors(voltages_, dt_);
  }

  if (use_sim_time_)
  {
    rosgraph_msgs::Clock clock;
    clock.clock = time_;
    clock_pub_.publish(clock);
  }
  history_.push_back({time_, simulation_->pose()});
  while (history_.size() > 2 && (time_ - history_.front().stamp).toSec() > kHistorySeconds)
    history_.pop_front();

  if (simulation_->inCollision() && !collision_reported_)
  {
    const Pose2D& pose = simulation_->pose();
    ROS_WARN("%s: collision at (%.3f, %.3f, %.3f), contact %d", ros::this_node::getName().c_str(),
             pose.x, pose.y, pose.theta, simulation_->contacts());
  }
  collision_reported_ = simulation_->inCollision();

  if (total_steps_ % wheel_state_every_ == 0 && !params_.wheels())  // wheels: the board's
  {
    publishWheelStates();
    if (params_.ideal())
      publishIdealOdometry();
  }
  if (total_steps_ % ground_truth_every_ == 0)
    publishGroundTruth();
  updateTrail();
  if (total_steps_ % trail_every_ == 0)
    trail_pub_.publish(trail_);
  if (total_steps_ % scan_every_ == 0)
    publishScan();
  if (!params_.ideal() && !odom_received_ && total_steps_ % ground_truth_every_ == 0)
    publishMapToOdom(time_, Pose2D());  // until the driver's odometry arrives, odom = start
}

void SimulatorNode::publishWheelStates()
{
  const WheelSpeeds positions = simulation_->encoderPositions();
  const WheelSpeeds speeds = simulation_->measuredWheelSpeeds();
  sensor_msgs::JointState state;
  state.header.stamp = time_;
  state.name = {kLeftWheelJoint, kRightWheelJoint};
  state.position = {positions.left, positions.right};
  state.velocity = {speeds.left, speeds.right};
  wheel_states_pub_.publish(state);
  if (params_.ideal())
    joint_states_pub_.publish(state);
}

void SimulatorNode::publishGroundTruth()
{
  nav_msgs::Odometry truth;
  truth.header.stamp = time_;
  truth.header.frame_id = params_.map_frame;
  truth.child_frame_id = params_.base_frame;
  truth.pose.pose = toPoseMsg(simulation_->pose());
  truth.twist.twist = toTwistMsg(simulation_->twist());
  ground_truth_pub_.publish(truth);
  std_msgs::Bool collision;
  collision.data = simulation_->inCollision();
  collision_pub_.publish(collision);
}

void SimulatorNode::publishIdealOdometry()
{
  // Odometry starts at the odom origin, which sits at the initial pose in the map: map -> odom is
  // that constant pose, odom -> base_link the truth relative to it.
  const tf2::Transform map_to_odom = toTf(params_.initial_pose);
  const Pose2D odom_pose = fromTf(map_to_odom.inverse() * toTf(simulation_->pose()));
  nav_msgs::Odometry odom;
  odom.header.stamp = time_;
  odom.header.frame_id = params_.odom_frame;
  odom.child_frame_id = params_.base_frame;
  odom.pose.pose = toPoseMsg(odom_pose);
  odom.twist.twist = toTwistMsg(simulation_->twist());
  odom_pub_.publish(odom);

  geometry_msgs::TransformStamped transform;
  transform.header = odom.header;
  transform.child_frame_id = params_.base_frame;
  transform.transform = toTransformMsg(odom_pose);
  tf_broadcaster_.sendTransform(transform);
  publishMapToOdom(time_, odom_pose);
}

void SimulatorNode::publishMapToOdom(const ros::Time& stamp, const Pose2D& odom_pose)
{
  if (!params_.publish_map_to_odom)
    return;
  // map -> odom = (map -> base_link, the truth) * (odom -> base_link, the odometry)^-1, both at
  // the odometry's stamp: map -> base_link through tf is then the true pose.
  const tf2::Transform map_to_odom = toTf(truePoseAt(stamp)) * toTf(odom_pose).inverse();
  geometry_msgs::TransformStamped transform;
  transform.header.stamp = stamp;
  transform.header.frame_id = params_.map_frame;
  transform.child_frame_id = params_.odom_frame;
  transform.transform = toTransformMsg(fromTf(map_to_odom));
  tf_broadcaster_.sendTransform(transform);
}

void SimulatorNode::updateTrail()
{
  const Pose2D& pose = simulation_->pose();
  if (!trail_.poses.empty())
  {
    const geometry_msgs::Point& last = trail_.poses.back().pose.position;
    if (std::hypot(pose.x - last.x, pose.y - last.y) < params_.trail_spacing)
      return;
  }
  geometry_msgs::PoseStamped stamped;
  stamped.header.stamp = time_;
  stamped.header.frame_id = params_.map_frame;
  stamped.pose = toPoseMsg(pose);
  trail_.poses.push_back(stamped);
  if (static_cast<int>(trail_.poses.size()) > params_.trail_max_poses)
    trail_.poses.erase(trail_.poses.begin(),
                       trail_.poses.begin() + params_.trail_max_poses / 10);  // amortised
  trail_.header.stamp = time_;
}

Pose2D SimulatorNode::truePoseAt(const ros::Time& stamp) const
{
  const auto later = std::lower_bound(history_.begin(), history_.end(), stamp,
                                      [](const Stamped& entry, const ros::Time& time)
                                      { return entry.stamp < time; });
  if (later == history_.end())
    return history_.back().pose;
  if (later == history_.begin())
    return later->pose;
  const auto earlier = std::prev(later);
  return (stamp - earlier->stamp) < (later->stamp - stamp) ? earlier->pose : later->pose;
}

void SimulatorNode::onWheelCmd(const WheelCmd::ConstPtr& msg)
{
  if (!std::isfinite(msg->right) || !std::isfinite(msg->left))
  {
    ROS_WARN_THROTTLE(1.0, "%s: non-finite wheel_cmd dropped", ros::this_node::getName().c_str());
    return;
  }
  voltages_ = {msg->right, msg->left};
  last_wheel_cmd_ = time_;
  if (lockstep_)
    lockstep_->onCommand(msg->header.stamp.toSec());
  wheel_cmd_timed_out_ = false;
}

void SimulatorNode::onTrueWheels(const sensor_msgs::JointState::ConstPtr& msg)
{
  const auto angle = [&msg](const char* joint, double& value)
  {
    const auto found = std::find(msg->name.begin(), msg->name.end(), joint);
    const auto index = static_cast<std::size_t>(found - msg->name.begin());
    if (found == msg->name.end() || index >= msg->position.size() ||
        !std::isfinite(msg->position[index]))
      return false;
    value = msg->position[index];
    return true;
  };
  WheelSpeeds angles;
  if (!angle(kRightWheelJoint, angles.right) || !angle(kLeftWheelJoint, angles.left))
  {
    ROS_WARN_THROTTLE(1.0, "%s: true_wheel_states without finite %s and %s positions dropped",
                      ros::this_node::getName().c_str(), kLeftWheelJoint, kRightWheelJoint);
    return;
  }
  if (true_wheels_received_)
  {
    pending_wheel_turn_.right += angles.right - true_wheel_angles_.right;
    pending_wheel_turn_.left += angles.left - true_wheel_angles_.left;
    // Over as many steps as the message period (at most 0.1 s, at least one step).
    const double period = (msg->header.stamp - true_wheels_stamp_).toSec();
    spread_steps_ = static_cast<int>(std::lround(std::clamp(period, dt_, 0.1) / dt_));
  }
  true_wheel_angles_ = angles;
  true_wheels_stamp_ = msg->header.stamp;
  true_wheels_received_ = true;
}

void SimulatorNode::onCmdVel(const geometry_msgs::Twist::ConstPtr& msg)
{
  if (!isFinite(*msg))
  {
    ROS_WARN_THROTTLE(1.0, "%s: non-finite cmd_vel dropped", ros::this_node::getName().c_str());
    return;
  }
  cmd_vel_ = toTwist2D(*msg);
  last_cmd_vel_ = time_;
  had_cmd_vel_ = true;
}

void SimulatorNode::onMap(const nav_msgs::OccupancyGrid::ConstPtr& msg)
{
  try
  {
    simulation_->setMap(fromMsg(*msg));
    ROS_INFO("%s: map %u x %u at %g m/cell: collisions are checked",
             ros::this_node::getName().c_str(), msg->info.width, msg->info.height,
             msg->info.resolution);
    if (simulation_->collides(simulation_->pose()))
      ROS_WARN("%s: the robot touches a wall of the new map", ros::this_node::getName().c_str());
  }
  catch (const std::invalid_argument& error)
  {
    ROS_ERROR("%s: map on %s refused, %s: %s", ros::this_node::getName().c_str(),
              map_sub_.getTopic().c_str(),
              simulation_->hasMap() ? "keeping the previous world" : "still no walls",
              error.what());
  }
}

void SimulatorNode::publishScan()
{
  const LaserScanParams& laser = params_.laser;
  sensor_msgs::LaserScan scan;
  scan.header.stamp = time_;
  scan.header.frame_id = params_.laser_frame;
  scan.angle_min = static_cast<float>(laser.angleMin());
  scan.angle_increment = static_cast<float>(laser.angleIncrement());
  scan.angle_max =
      static_cast<float>(laser.angleMin() + (laser.num_beams - 1) * laser.angleIncrement());
  scan.scan_time = static_cast<float>(scan_every_ * dt_);
  scan.range_min = static_cast<float>(laser.range_min);
  scan.range_max = static_cast<float>(laser.range_max);
  // All beams of a scan at once: the robot moves < 1 cm within one scan at its top speed.
  const Pose2D pose = composePoses(simulation_->pose(), params_.laser_mount);
  scan.ranges = laser_->scan(pose, simulation_->hasMap() ? &simulation_->map() : nullptr,
                             params_.simulation.occupied_threshold, simulation_->obstacles());
  scan_pub_.publish(scan);
}

void SimulatorNode::publishObstacles()
{
  obstacles_pub_.publish(toObstacleMarkers(simulation_->obstacles(), params_.map_frame, time_));
}

void SimulatorNode::onObstacleUpdates(const visualization_msgs::MarkerArray::ConstPtr& msg)
{
  try
  {
    applyObstacleMarkers(*msg, params_.map_frame, simulation_->obstacles());
  }
  catch (const std::invalid_argument& error)
  {
    ROS_ERROR("%s: obstacle update: %s", ros::this_node::getName().c_str(), error.what());
  }
  ROS_INFO("%s: %zu unplanned obstacles", ros::this_node::getName().c_str(),
           simulation_->obstacles().all().size());
  if (simulation_->collides(simulation_->pose()))
    ROS_WARN("%s: an obstacle was put onto the robot", ros::this_node::getName().c_str());
  publishObstacles();
}

void SimulatorNode::onOdom(const nav_msgs::Odometry::ConstPtr& msg)
{
  odom_received_ = true;
  publishMapToOdom(msg->header.stamp, toPose2D(msg->pose.pose));
}

}  // namespace diff_drive_nav
