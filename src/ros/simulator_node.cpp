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
#include "diff_drive_nav/ros/logging.h"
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
/// Lockstep: wall time the clock waits for a wheel_cmd or a controller tick before it runs on
/// without one [s]. A dead node costs it once; a live one that a loaded machine did not schedule
/// for 0.25 s (seen at load 40) let the clock run on, the motors stop and the tracking fail.
constexpr double kLockstepWallTimeout = 1.0;
/// Outgoing queue of ~collision [messages]: seconds of ground truths for a slow subscriber.
constexpr int kCollisionQueue = 1000;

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

constexpr char kLogName[] = "simulator";

/// Reads the simulator's parameters (and the robot's) and validates them.
SimulatorParams readSimulatorParams(ParameterReader& reader, const ros::NodeHandle& private_nh)
{
  SimulatorParams p;
  SimulationParams& s = p.simulation;
  s.robot = reader.robot();
  reader.readChoice("mode", p.mode, parseSimulatorMode);
  reader.read("x", p.initial_pose.x, "m");
  reader.read("y", p.initial_pose.y, "m");
  reader.read("theta", p.initial_pose.theta, "rad");
  reader.read("physics_rate", p.physics_rate, "Hz");
  reader.read("wheel_state_rate", p.wheel_state_rate, "Hz");
  reader.read("ground_truth_rate", p.ground_truth_rate, "Hz");
  reader.read("trail_rate", p.trail_rate, "Hz");
  reader.read("trail_spacing", p.trail_spacing, "m");
  reader.read("trail_max_poses", p.trail_max_poses);
  reader.read("real_time_factor", p.real_time_factor);
  reader.read("wheel_cmd_timeout", p.wheel_cmd_timeout, "s");
  reader.read("cmd_timeout", p.cmd_timeout, "s");
  reader.read("lockstep_lead", p.lockstep_lead, "s");
  reader.read("controller_lockstep_lead", p.controller_lockstep_lead, "s");
  reader.read("map_frame", p.map_frame);
  reader.read("odom_frame", p.odom_frame);
  reader.read("base_frame", p.base_frame);
  reader.read("motor_gain", s.motor.gain, "rad/s/V");
  reader.read("motor_time_constant", s.motor.time_constant, "s");
  reader.read("max_voltage", s.motor.max_voltage, "V");
  reader.read("ticks_per_revolution", s.encoder.ticks_per_revolution);
  reader.read("encoder_noise", s.encoder.noise, "rad/sqrt(rad)");
  reader.read("velocity_noise", s.velocity_noise, "rad/s");
  reader.readInteger("seed", s.seed);
  reader.readInteger("occupied_threshold", s.occupied_threshold);
  LaserScanParams& laser = p.laser;
  reader.read("laser_fov", laser.fov, "rad");
  reader.read("laser_num_beams", laser.num_beams);
  reader.read("laser_range_min", laser.range_min, "m");
  reader.read("laser_range_max", laser.range_max, "m");
  reader.read("laser_range_noise", laser.range_noise, "m");
  reader.read("laser_rate", laser.rate, "Hz");
  reader.read("laser_x", p.laser_mount.x, "m");
  reader.read("laser_y", p.laser_mount.y, "m");
  reader.read("laser_yaw", p.laser_mount.theta, "rad");
  reader.read("laser_frame", p.laser_frame);
  XmlRpc::XmlRpcValue list;
  if (private_nh.getParam("obstacles", list))
    p.obstacles = obstaclesFromParam(list);
  reader.note("obstacles", p.obstacles.size(), "");
  reader.read("publish_map_to_odom", p.publish_map_to_odom);
  reader.read("wheel_radius_error", p.wheel_radius_error);
  reader.read("wheel_separation_error", p.wheel_separation_error);
  p.validate();
  return p;
}
}  // namespace

SimulatorNode::SimulatorNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh)
    : history_(kHistorySeconds)
{
  ParameterReader reader(nh, private_nh);
  params_ = readSimulatorParams(reader, private_nh);
  SimulatorParams& p = params_;
  SimulationParams& s = p.simulation;
  // The true robot differs from its calibration (robot.yaml, which the driver's odometry uses).
  s.robot.wheel_radius *= 1.0 + p.wheel_radius_error;
  s.robot.wheel_separation *= 1.0 + p.wheel_separation_error;

  use_sim_time_ = ros::Time::isSimTime() || nh.param("/use_sim_time", false);
  if (!use_sim_time_ && p.real_time_factor != 1.0)
  {
    ROS_WARN_NAMED(kLogName, "%s: real_time_factor = %g needs use_sim_time; running in real time",
                   nodeName(), p.real_time_factor);
    p.real_time_factor = 1.0;
  }
  simulation_ = std::make_unique<DiffDriveSimulation>(p.simulation, p.initial_pose);
  dt_ = 1.0 / p.physics_rate;
  wheel_turns_ = std::make_unique<WheelTurnSpread>(dt_);
  wheel_cmd_watchdog_ = CommandWatchdog(p.wheel_cmd_timeout);
  cmd_vel_watchdog_ = CommandWatchdog(p.cmd_timeout);
  wheel_state_every_ = decimation(p.physics_rate, p.wheel_state_rate);
  ground_truth_every_ = decimation(p.physics_rate, p.ground_truth_rate);
  trail_every_ = decimation(p.physics_rate, p.trail_rate);
  scan_every_ = decimation(p.physics_rate, p.laser.rate);
  laser_ = std::make_unique<LaserScanner>(p.laser, s.seed);
  for (const Obstacle& obstacle : p.obstacles)
    simulation_->obstacles().add(obstacle);

  reader.note("clock", use_sim_time_ ? "/clock (use_sim_time)" : "wall time", "");
  reader.note("wheel_states", p.physics_rate / wheel_state_every_, "Hz");
  reader.note("scan", p.physics_rate / scan_every_, "Hz");
  reader.note("true_wheel_radius", s.robot.wheel_radius, "m");
  reader.note("true_wheel_separation", s.robot.wheel_separation, "m");
  reader.log(kLogName);

  if (use_sim_time_)
    clock_pub_ = nh.advertise<rosgraph_msgs::Clock>("/clock", 10);
  wheel_states_pub_ = nh.advertise<sensor_msgs::JointState>("wheel_states", 10);
  ground_truth_pub_ = private_nh.advertise<nav_msgs::Odometry>("ground_truth", 10);
  // One message per ground truth, the contact in a few of them: with a queue of 1 a subscriber
  // slowed by a loaded machine missed a contact of a few steps, overwritten by the next
  // message (exploration.test passed twice with contacts the simulator logged).
  collision_pub_ = private_nh.advertise<std_msgs::Bool>("collision", kCollisionQueue, true);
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
      wheel_cmd_sub_ = nh.subscribe("wheel_cmd", 10, &SimulatorNode::onWheelCmd, this,
                                    ros::TransportHints().tcpNoDelay());  // lockstep's answer
    odom_sub_ = nh.subscribe("odom", 10, &SimulatorNode::onOdom, this,
                             ros::TransportHints().tcpNoDelay());  // map -> odom follows at once
  }
  PoseTrailParams trail;
  trail.spacing = p.trail_spacing;
  trail.max_poses = p.trail_max_poses;
  trail_ = std::make_unique<PoseTrail>(trail);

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
  // Own /clock driving the motor driver: the clock waits for its commands, so a factor the
  // machine cannot sustain runs slower with the same outcome.
  if (use_sim_time_ && !p.ideal() && !p.wheels() && p.lockstep_lead > 0.0)
  {
    LockstepGateParams lockstep;
    lockstep.max_lead = p.lockstep_lead;
    lockstep.wall_timeout = kLockstepWallTimeout;
    lockstep_ = std::make_unique<LockstepGate>(lockstep);
    ROS_INFO_NAMED(kLogName,
                   "%s: /clock in lockstep with wheel_cmd: at most %g s ahead of its stamp",
                   nodeName(), p.lockstep_lead);
    if (p.controller_lockstep_lead > 0.0)
    {
      // The controller's commands reach the wheels through the driver, which answers at once:
      // the clock must also wait for each control tick, or a busy controller falls behind it.
      controller_follower_ = lockstep_->addFollower(p.controller_lockstep_lead);
      controller_tick_sub_ = nh.subscribe("controller/tick", 10, &SimulatorNode::onControllerTick,
                                          this, ros::TransportHints().tcpNoDelay());
      ROS_INFO_NAMED(kLogName, "%s: and with controller/tick: at most %g s ahead of its stamp",
                     nodeName(), p.controller_lockstep_lead);
    }
  }
  history_.add(0.0, simulation_->pose());
  if (simulation_->collides(p.initial_pose))
    ROS_WARN_NAMED(kLogName, "%s: the initial pose touches a wall", nodeName());
  std_msgs::Bool collision;
  collision_pub_.publish(collision);
  publishObstacles();
  timer_ = nh.createWallTimer(ros::WallDuration(dt_ / p.real_time_factor),
                              &SimulatorNode::onWallTick, this);
}

void SimulatorNode::onWallTick(const ros::WallTimerEvent&)
{
  // StepPacer: late ticks are caught up; after a stall the clock skips (wall time) or slows
  // (own /clock) instead of lagging the wall clock for good.
  const PacerTick tick = pacer_->tick(ros::WallTime::now().toSec());
  if (tick.skipped > 0.0)
    ROS_WARN_THROTTLE_NAMED(
        kSlowWarningPeriod, kLogName,
        "%s: stalled: skipped %.3f s of simulated time to stay on the wall clock", nodeName(),
        tick.skipped);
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
    const bool driver = lockstep_->timedOutLast(0);
    const bool controller = lockstep_->timedOutLast(controller_follower_);
    ROS_WARN_THROTTLE_NAMED(kSlowWarningPeriod, kLogName,
                            "%s: no %s%s%s for %g s of wall time: the clock runs on without it",
                            nodeName(), driver ? "wheel_cmd" : "",
                            driver && controller ? " and no " : "",
                            controller ? "controller/tick" : "", kLockstepWallTimeout);
  }
}

void SimulatorNode::step()
{
  ++total_steps_;
  const ros::Time previous = time_;
  time_ = time_start_ + ros::Duration(pacer_->advance());
  if (params_.ideal())
  {
    if (cmd_vel_watchdog_.expired((time_ - time_start_).toSec()))
      cmd_vel_ = Twist2D();
    simulation_->stepTwist(cmd_vel_, dt_);
  }
  else if (params_.wheels())
  {
    // The wheels' turn reported by the last true_wheel_states, spread over the steps of one
    // message period (WheelTurnSpread).
    const double dt = (time_ - previous).toSec();
    const WheelSpeeds speeds = wheel_turns_->next(dt);
    simulation_->stepTwist(forwardKinematics(params_.simulation.robot.geometry(), speeds), dt);
  }
  else
  {
    if (wheel_cmd_watchdog_.justExpired((time_ - time_start_).toSec()))
    {
      voltages_ = WheelVoltages();
      ROS_WARN_NAMED(kLogName, "%s: no wheel_cmd for %g s, motors off", nodeName(),
                     params_.wheel_cmd_timeout);
    }
    simulation_->stepMotors(voltages_, dt_);
  }

  history_.add((time_ - time_start_).toSec(), simulation_->pose());

  if (simulation_->inCollision() && !collision_reported_)
  {
    const Pose2D& pose = simulation_->pose();
    ROS_WARN_NAMED(kLogName, "%s: collision at (%.3f, %.3f, %.3f), contact %d", nodeName(), pose.x,
                   pose.y, pose.theta, simulation_->contacts());
  }
  collision_reported_ = simulation_->inCollision();
  contact_since_published_ = contact_since_published_ || collision_reported_;

  if (total_steps_ % wheel_state_every_ == 0 && !params_.wheels())  // wheels: the board's
  {
    publishWheelStates();
    if (params_.ideal())
      publishIdealOdometry();
  }
  if (total_steps_ % ground_truth_every_ == 0)
    publishGroundTruth();
  trail_->add((time_ - time_start_).toSec(), simulation_->pose());
  if (total_steps_ % trail_every_ == 0)
    publishTrail();
  if (total_steps_ % scan_every_ == 0)
    publishScan();
  if (!params_.ideal() && !odom_received_ && total_steps_ % ground_truth_every_ == 0)
    publishMapToOdom(time_, Pose2D());  // until the driver's odometry arrives, odom = start
  // The clock last: a node's timer that fires at this time finds the state of this time (the
  // encoders above) already sent, in every run (lockstep).
  if (use_sim_time_)
  {
    rosgraph_msgs::Clock clock;
    clock.clock = time_;
    clock_pub_.publish(clock);
  }
}

void SimulatorNode::publishWheelStates()
{
  const WheelAngles positions = simulation_->encoderPositions();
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
  // A contact between two ground truths counts too (a corner grazed for a few physics steps).
  collision.data = simulation_->inCollision() || contact_since_published_;
  contact_since_published_ = false;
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

void SimulatorNode::publishTrail()
{
  nav_msgs::Path trail;
  trail.header.frame_id = params_.map_frame;
  trail.poses.reserve(trail_->poses().size());
  for (const StampedPose& kept : trail_->poses())
  {
    geometry_msgs::PoseStamped stamped;
    stamped.header.stamp = time_start_ + ros::Duration(kept.time);
    stamped.header.frame_id = params_.map_frame;
    stamped.pose = toPoseMsg(kept.pose);
    trail.poses.push_back(stamped);
  }
  if (!trail.poses.empty())
    trail.header.stamp = trail.poses.back().header.stamp;  // when the robot was last there
  trail_pub_.publish(trail);
}

Pose2D SimulatorNode::truePoseAt(const ros::Time& stamp) const
{
  return history_.at((stamp - time_start_).toSec());
}

void SimulatorNode::onWheelCmd(const WheelCmd::ConstPtr& msg)
{
  if (!std::isfinite(msg->right) || !std::isfinite(msg->left))
  {
    ROS_WARN_THROTTLE_NAMED(kBadInputLogPeriod, kLogName, "%s: non-finite wheel_cmd dropped",
                            nodeName());
    return;
  }
  voltages_ = {msg->right, msg->left};
  wheel_cmd_watchdog_.feed((time_ - time_start_).toSec());
  if (lockstep_)
    lockstep_->onCommand(msg->header.stamp.toSec());
}

void SimulatorNode::onControllerTick(const std_msgs::Header::ConstPtr& msg)
{
  lockstep_->onAnswer(controller_follower_, msg->stamp.toSec());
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
  WheelAngles angles;
  if (!angle(kRightWheelJoint, angles.right) || !angle(kLeftWheelJoint, angles.left))
  {
    ROS_WARN_THROTTLE_NAMED(kBadInputLogPeriod, kLogName,
                            "%s: true_wheel_states without finite %s and %s positions dropped",
                            nodeName(), kLeftWheelJoint, kRightWheelJoint);
    return;
  }
  wheel_turns_->report(angles, (msg->header.stamp - time_start_).toSec());
}

void SimulatorNode::onCmdVel(const geometry_msgs::Twist::ConstPtr& msg)
{
  if (!isFinite(*msg))
  {
    ROS_WARN_THROTTLE_NAMED(kBadInputLogPeriod, kLogName, "%s: non-finite cmd_vel dropped",
                            nodeName());
    return;
  }
  // Held to the robot's speed limits, keeping the curvature, as the motor driver does: the body
  // would otherwise jump by v / physics_rate a step (1e308: 2.5e305 m, then the pose overflows).
  const RobotParams& robot = params_.simulation.robot;
  cmd_vel_ = saturateTwist(toTwist2D(*msg), robot.max_linear_speed, robot.max_angular_speed);
  cmd_vel_watchdog_.feed((time_ - time_start_).toSec());
}

void SimulatorNode::onMap(const nav_msgs::OccupancyGrid::ConstPtr& msg)
{
  try
  {
    simulation_->setMap(fromMsg(*msg));
    ROS_INFO_NAMED(kLogName, "%s: map %u x %u at %g m/cell: collisions are checked", nodeName(),
                   msg->info.width, msg->info.height, msg->info.resolution);
    if (simulation_->collides(simulation_->pose()))
      ROS_WARN_NAMED(kLogName, "%s: the robot touches a wall of the new map", nodeName());
  }
  catch (const std::invalid_argument& error)
  {
    ROS_ERROR_NAMED(
        kLogName, "%s: map on %s refused, %s: %s", nodeName(), map_sub_.getTopic().c_str(),
        simulation_->hasMap() ? "keeping the previous world" : "still no walls", error.what());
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
    ROS_ERROR_NAMED(kLogName, "%s: obstacle update: %s", nodeName(), error.what());
  }
  ROS_INFO_NAMED(kLogName, "%s: %zu unplanned obstacles", nodeName(),
                 simulation_->obstacles().all().size());
  if (simulation_->collides(simulation_->pose()))
    ROS_WARN_NAMED(kLogName, "%s: an obstacle was put onto the robot", nodeName());
  publishObstacles();
}

void SimulatorNode::onOdom(const nav_msgs::Odometry::ConstPtr& msg)
{
  odom_received_ = true;
  publishMapToOdom(msg->header.stamp, toPose2D(msg->pose.pose));
}

}  // namespace diff_drive_nav
