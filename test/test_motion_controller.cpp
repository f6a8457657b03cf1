// The controller in closed loop with the core's ideal unicycle (integrateUnicycle, the command
// held for one control period): each law reaches its goal, the sequencing (backward driving,
// turn before tracking, hand-off at the end, goal latch) behaves as documented.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <vector>

#include "diff_drive_nav/core/angles.h"
#include "diff_drive_nav/core/kinematics.h"
#include "diff_drive_nav/core/motion_controller.h"
#include "reference_curves.h"

namespace diff_drive_nav
{
namespace
{
constexpr double kControlPeriod = 0.02;              // 50 Hz, the node's default rate [s]
constexpr double kMillimetre = 1e-3;                 // [m]
constexpr double kTenthDegree = 0.1 * M_PI / 180.0;  // [rad]

double distance(const Pose2D& a, const Pose2D& b)
{
  return std::hypot(a.x - b.x, a.y - b.y);
}

/// One simulated run: the poses and controller outputs at every cycle.
struct ClosedLoopRun
{
  std::vector<Pose2D> poses;  ///< Pose at the start of each cycle
  std::vector<ControllerOutput> outputs;
  Pose2D final_pose;
};

/// Runs the controller on the ideal unicycle for `duration` seconds from `start`.
ClosedLoopRun simulate(MotionController& controller, const Pose2D& start, double duration,
                       double start_time = 0.0)
{
  ClosedLoopRun run;
  Pose2D pose = start;
  const int cycles = static_cast<int>(std::lround(duration / kControlPeriod));
  for (int i = 0; i < cycles; ++i)
  {
    const ControllerOutput output = controller.update(pose, start_time + i * kControlPeriod);
    run.poses.push_back(pose);
    run.outputs.push_back(output);
    pose = integrateUnicycle(pose, output.command, kControlPeriod);
  }
  run.final_pose = pose;
  return run;
}

/// Start poses around a goal at the origin facing +x: ahead, behind, beside, facing away and
/// in between, 1 m to 3 m away.
std::vector<Pose2D> startPosesAround()
{
  std::vector<Pose2D> poses;
  for (int bearing = 0; bearing < 8; ++bearing)
  {
    const double angle = bearing * M_PI / 4.0;
    const double radius = 1.0 + 0.25 * bearing;
    // Alternate between facing the goal, facing away from it and facing sideways.
    const double heading = angle + M_PI + (bearing % 3 - 1) * M_PI / 2.0;
    poses.push_back({radius * std::cos(angle), radius * std::sin(angle), wrapAngle(heading)});
  }
  poses.push_back({-1.0, 0.0, 0.0});       // goal straight ahead
  poses.push_back({1.0, 0.0, 0.0});        // goal straight behind, same heading
  poses.push_back({0.0, 1.0, 0.0});        // beside
  poses.push_back({0.0, -1.0, M_PI});      // beside, facing away from the goal heading
  poses.push_back({-2.0, 0.5, M_PI});      // goal behind, heading opposite to the goal's
  poses.push_back({0.3, -0.2, M_PI / 2});  // close, sideways
  return poses;
}

ControllerParams pointParams(ControlMode mode, double xy_tolerance, double yaw_tolerance)
{
  ControllerParams params;
  params.mode = mode;
  params.xy_tolerance = xy_tolerance;
  params.yaw_tolerance = yaw_tolerance;
  return params;
}

// --- Point-to-point (SPEC §4.1) ----------------------------------------------------------------

TEST(PointToPoint, ReachesTheGoalWithinAMillimetreAndATenthOfADegree)
{
  const Pose2D goal{0.0, 0.0, 0.0};
  for (const Pose2D& start : startPosesAround())
  {
    MotionController controller(pointParams(ControlMode::kPointToPoint, kMillimetre, kTenthDegree));
    controller.setGoal(goal);
    const ClosedLoopRun run = simulate(controller, start, 40.0);
    EXPECT_TRUE(run.outputs.back().goal_reached)
        << "from " << start.x << ", " << start.y << ", " << start.theta;
    EXPECT_LT(distance(run.final_pose, goal), kMillimetre);
    EXPECT_LT(std::abs(angleDifference(run.final_pose.theta, goal.theta)), kTenthDegree);
  }
}

TEST(PointToPoint, StopsDeadAtTheGoalWithoutCreepingOrOscillating)
{
  const Pose2D goal{1.0, -0.5, 0.7};
  for (const Pose2D& offset : startPosesAround())
  {
    const Pose2D start{goal.x + offset.x, goal.y + offset.y, offset.theta};
    MotionController controller(pointParams(ControlMode::kPointToPoint, 0.02, 0.03));
    controller.setGoal(goal);
    const ClosedLoopRun run = simulate(controller, start, 60.0);
    // Find the first reached cycle; from there on every command is exactly zero.
    std::size_t reached = run.outputs.size();
    for (std::size_t i = 0; i < run.outputs.size(); ++i)
    {
      if (run.outputs[i].goal_reached)
      {
        reached = i;
        break;
      }
    }
    ASSERT_LT(reached, run.outputs.size()) << "never reached from " << start.x << ", " << start.y;
    for (std::size_t i = reached; i < run.outputs.size(); ++i)
    {
      EXPECT_EQ(run.outputs[i].command.v, 0.0);
      EXPECT_EQ(run.outputs[i].command.omega, 0.0);
    }
    EXPECT_LT(distance(run.final_pose, goal), 0.02);
    EXPECT_LT(std::abs(angleDifference(run.final_pose.theta, goal.theta)), 0.03);
    // Driving direction flips at most once (into or out of reverse), never back and forth.
    int sign_changes = 0;
    for (std::size_t i = 1; i < reached; ++i)
    {
      if (run.outputs[i].command.v * run.outputs[i - 1].command.v < 0.0)
        ++sign_changes;
    }
    EXPECT_LE(sign_changes, 1) << "from " << start.x << ", " << start.y << ", " << start.theta;
  }
}

TEST(PointToPoint, DrivesBackwardsToAGoalBehind)
{
  MotionController controller(pointParams(ControlMode::kPointToPoint, 0.02, 0.03));
  const Pose2D goal{-1.5, 0.2, 0.0};
  controller.setGoal(goal);
  const ClosedLoopRun run = simulate(controller, {0.0, 0.0, 0.0}, 30.0);
  for (const ControllerOutput& output : run.outputs)
    EXPECT_LE(output.command.v, 0.0);
  EXPECT_TRUE(run.outputs.back().goal_reached);
  EXPECT_EQ(run.outputs[1].direction, DriveDirection::kBackward);
}

TEST(PointToPoint, HysteresisKeepsTheDirectionWhenTheGoalIsAbeam)
{
  // The goal sits at |alpha| just above pi/2 and the robot is pushed to either side of pi/2
  // every cycle (a noisy pose): the driving direction must not follow the noise.
  ControllerParams params = pointParams(ControlMode::kPointToPoint, 0.02, 0.03);
  MotionController controller(params);
  controller.setGoal({0.0, 1.0, 0.0});
  int switches = 0;
  DriveDirection previous = DriveDirection::kForward;
  for (int i = 0; i < 100; ++i)
  {
    const double jitter = (i % 2 == 0 ? 1.0 : -1.0) * 0.5 * params.reverse_hysteresis;
    const ControllerOutput output = controller.update({0.0, 0.0, -jitter}, i * kControlPeriod);
    if (i > 0 && output.direction != previous)
      ++switches;
    previous = output.direction;
  }
  EXPECT_EQ(switches, 0);
}

TEST(PointToPoint, SaturatedFarAwayStaysStableAndWithinTheLimits)
{
  // 20 m away k_rho rho asks for 20 m/s; the limiter scales v and omega together, which only
  // slows the (linear-in-(v, omega)) error dynamics down: it still converges.
  ControllerParams params = pointParams(ControlMode::kPointToPoint, 0.02, 0.03);
  MotionController controller(params);
  const Pose2D goal{20.0, -5.0, M_PI / 2.0};
  controller.setGoal(goal);
  const ClosedLoopRun run = simulate(controller, {0.0, 0.0, M_PI}, 150.0);
  for (const ControllerOutput& output : run.outputs)
  {
    EXPECT_LE(std::abs(output.command.v), params.limits.max_linear_speed + 1e-12);
    EXPECT_LE(std::abs(output.command.omega), params.limits.max_angular_speed + 1e-12);
  }
  EXPECT_TRUE(run.outputs.back().goal_reached);
  EXPECT_LT(distance(run.final_pose, goal), 0.02);
}

TEST(PointToPoint, AccelerationLimitHoldsEveryCycle)
{
  ControllerParams params = pointParams(ControlMode::kPointToPoint, 0.02, 0.03);
  MotionController controller(params);
  controller.setGoal({2.0, 1.0, 0.0});
  const ClosedLoopRun run = simulate(controller, {0.0, 0.0, 0.0}, 30.0);
  constexpr double kRounding = 1e-12;
  for (std::size_t i = 1; i < run.outputs.size(); ++i)
  {
    if (run.outputs[i].phase == ControlPhase::kReached)
      break;  // the stop at the goal is deliberately not ramped
    const Twist2D& now = run.outputs[i].command;
    const Twist2D& before = run.outputs[i - 1].command;
    EXPECT_LE(std::abs(now.v - before.v),
              params.limits.acceleration.max_linear * kControlPeriod + kRounding);
    EXPECT_LE(std::abs(now.omega - before.omega),
              params.limits.acceleration.max_angular * kControlPeriod + kRounding);
  }
  EXPECT_TRUE(run.outputs.back().goal_reached);
}

TEST(PointToPoint, ALateCycleRampsOverAtMostTwoControlPeriods)
{
  // A loaded machine: the cycles stop for half a second while the robot keeps the last command.
  ControllerParams params = pointParams(ControlMode::kPointToPoint, 0.02, 0.03);
  MotionController controller(params);
  controller.setControlPeriod(kControlPeriod);
  controller.setGoal({3.0, 0.0, 0.0});
  Pose2D pose{0.0, 0.0, 0.0};
  Twist2D previous = controller.update(pose, 0.0).command;
  double time = 0.0;
  for (int cycle = 1; cycle < 100; ++cycle)
  {
    time += cycle == 20 ? 0.5 : kControlPeriod;
    const Twist2D command = controller.update(pose, time).command;
    EXPECT_LE(std::abs(command.v - previous.v),
              2.0 * kControlPeriod * params.limits.acceleration.max_linear + 1e-12)
        << "cycle " << cycle;
    pose = integrateUnicycle(pose, command, kControlPeriod);
    previous = command;
  }
  EXPECT_GT(previous.v, 0.3);  // it did get under way

  // Without a period (the default) the late cycle may take the whole ramp at once.
  MotionController uncapped(params);
  uncapped.setGoal({3.0, 0.0, 0.0});
  uncapped.update({0.0, 0.0, 0.0}, 0.0);
  EXPECT_GT(uncapped.update({0.0, 0.0, 0.0}, 0.5).command.v,
            10.0 * kControlPeriod * params.limits.acceleration.max_linear);
}

TEST(PointToPoint, PassesIntermediateWaypointsInOrder)
{
  ControllerParams params = pointParams(ControlMode::kPointToPoint, 0.02, 0.03);
  MotionController controller(params);
  const std::vector<Pose2D> waypoints{{1.0, 0.0, 0.0}, {1.0, 1.0, M_PI / 2}, {0.0, 1.0, M_PI}};
  controller.setWaypoints(waypoints);
  const ClosedLoopRun run = simulate(controller, {0.0, 0.0, 0.0}, 60.0);
  // Each intermediate waypoint is passed within waypoint_tolerance before the goal is reached.
  std::size_t next = 0;
  for (const Pose2D& pose : run.poses)
  {
    if (next + 1 < waypoints.size() && distance(pose, waypoints[next]) < params.waypoint_tolerance)
      ++next;
  }
  EXPECT_EQ(next, waypoints.size() - 1);
  EXPECT_TRUE(run.outputs.back().goal_reached);
  EXPECT_LT(distance(run.final_pose, waypoints.back()), 0.02);
  EXPECT_LT(std::abs(angleDifference(run.final_pose.theta, M_PI)), 0.03);
}

// --- Arrival at rest -----------------------------------------------------------------------------

/// A robot that follows the command with a first-order lag of time constant tau [s] (the wheels'
/// loops), seen through a pose that is delay_cycles control periods old (a loaded machine's tf).
struct LaggingRobot
{
  double tau = 0.1;
  int delay_cycles = 0;
  Pose2D pose;                  ///< True pose
  Twist2D twist;                ///< True twist
  std::vector<Pose2D> history;  ///< True pose at the start of each cycle

  void step(const Twist2D& command)
  {
    history.push_back(pose);
    const double a = 1.0 - std::exp(-kControlPeriod / tau);
    twist.v += a * (command.v - twist.v);
    twist.omega += a * (command.omega - twist.omega);
    pose = integrateUnicycle(pose, twist, kControlPeriod);
  }
  /// The measured pose at cycle i and its stamp: the true pose delay_cycles earlier.
  Pose2D measured(int i) const
  {
    const int seen = std::max(0, i - delay_cycles);
    return seen < static_cast<int>(history.size()) ? history[seen] : pose;
  }
};

TEST(Arrival, TheGoalIsReachedOnlyOnceTheLaggingRobotIsAtRestInsideTheTolerances)
{
  // The turn stops at half the yaw tolerance of the measured pose; the true robot still turns
  // (wheel lag) and the pose is 0.1 s old: "reached" must wait until the robot has stopped.
  const ControllerParams params = pointParams(ControlMode::kPointToPoint, 0.02, 0.03);
  for (const double goal_heading : {M_PI / 2.0, -2.5, M_PI})
  {
    MotionController controller(params);
    const Pose2D goal{0.0, 0.0, goal_heading};
    controller.setGoal(goal);
    LaggingRobot robot;
    robot.delay_cycles = 5;
    robot.pose = {-1.0, 0.2, 0.0};
    int reached_at = -1;
    int i = 0;
    for (; i < 3000 && reached_at < 0; ++i)
    {
      const double stamp = std::max(0, i - robot.delay_cycles) * kControlPeriod;
      const ControllerOutput output =
          controller.update(robot.measured(i), i * kControlPeriod, stamp);
      if (output.goal_reached)
        reached_at = i;
      robot.step(output.command);
    }
    ASSERT_GE(reached_at, 0) << "never reached the heading " << goal_heading;
    // At the moment it says "reached", the true robot is at rest ...
    EXPECT_LT(std::abs(robot.twist.v), 0.005) << goal_heading;
    EXPECT_LT(std::abs(robot.twist.omega), 0.01) << goal_heading;
    // ... inside the tolerances, and stays there (zero commands from here on).
    for (; i < reached_at + 100; ++i)
    {
      const double stamp = std::max(0, i - robot.delay_cycles) * kControlPeriod;
      const ControllerOutput output =
          controller.update(robot.measured(i), i * kControlPeriod, stamp);
      EXPECT_EQ(output.command.omega, 0.0);
      robot.step(output.command);
    }
    EXPECT_LT(distance(robot.pose, goal), params.xy_tolerance) << goal_heading;
    EXPECT_LT(std::abs(angleDifference(robot.pose.theta, goal.theta)), params.yaw_tolerance)
        << goal_heading;
  }
}

TEST(Arrival, APoseThatStopsUpdatingDoesNotPassForARobotAtRest)
{
  MotionController controller(pointParams(ControlMode::kPointToPoint, 0.02, 0.03));
  const Pose2D goal{0.0, 0.0, 0.0};
  controller.setGoal(goal);
  // At the goal, inside half the tolerances: the turn stops at once.
  const Pose2D at_goal{0.001, 0.0, 0.005};
  ControllerOutput output = controller.update(at_goal, 0.0, 0.0);
  EXPECT_EQ(output.phase, ControlPhase::kAlign);
  EXPECT_EQ(output.command.omega, 0.0);
  // Two seconds of control cycles, but the pose keeps its stamp: not known to be at rest.
  for (double t = kControlPeriod; t < 2.0; t += kControlPeriod)
  {
    output = controller.update(at_goal, t, 0.0);
    ASSERT_FALSE(output.goal_reached) << "t = " << t;
    EXPECT_EQ(output.command.v, 0.0);
    EXPECT_EQ(output.command.omega, 0.0);
  }
  // The poses' stamps go on (a late pose stamped 0.1 s, then every cycle), the robot does not
  // move: reached with the first pose stamped the settle time after the turn stopped.
  double stamp = 0.1;
  double time = 2.0;
  while (!output.goal_reached && stamp < 1.0)
  {
    output = controller.update(at_goal, time, stamp);
    stamp += kControlPeriod;
    time += kControlPeriod;
  }
  EXPECT_TRUE(output.goal_reached);
  EXPECT_EQ(output.phase, ControlPhase::kReached);
  EXPECT_NEAR(stamp - kControlPeriod, MotionController::kSettleTime, kControlPeriod);
}

TEST(Arrival, AJitteringPoseAtRestIsReachedAfterTheLongestSettleTime)
{
  // A localizer's corrections move the pose of a robot at rest by a few millimetres and
  // milliradians: it never holds still within kSettleDistance / kSettleYaw, but after
  // kMaxSettleTime of zero command the wheels have stopped and the goal (inside the
  // tolerances) is reached.
  MotionController controller(pointParams(ControlMode::kPointToPoint, 0.02, 0.03));
  controller.setGoal({0.0, 0.0, 0.0});
  ControllerOutput output = controller.update({0.0, 0.0, 0.005}, 0.0);
  ASSERT_EQ(output.command.omega, 0.0);
  double t = 0.0;
  int cycle = 0;
  while (!output.goal_reached && t < 3.0)
  {
    ++cycle;
    t = cycle * kControlPeriod;
    const double sign = cycle % 2 == 0 ? 1.0 : -1.0;
    output = controller.update({0.003 * sign, 0.0, 0.005 + 0.004 * sign}, t);
    EXPECT_EQ(output.command.omega, 0.0) << "t = " << t;
  }
  EXPECT_TRUE(output.goal_reached);
  EXPECT_NEAR(t, MotionController::kMaxSettleTime, kControlPeriod);
}

TEST(Arrival, ComingToRestOutsideTheHeadingToleranceTurnsAgain)
{
  const ControllerParams params = pointParams(ControlMode::kPointToPoint, 0.02, 0.03);
  MotionController controller(params);
  const Pose2D goal{0.0, 0.0, 0.0};
  controller.setGoal(goal);
  ControllerOutput output = controller.update({0.0, 0.0, 0.01}, 0.0);
  ASSERT_EQ(output.command.omega, 0.0);  // the turn stopped inside half the tolerance
  // The robot coasted on and stopped 0.05 rad past the goal heading (more than yaw_tolerance).
  const Pose2D coasted{0.0, 0.0, -0.05};
  double t = kControlPeriod;
  for (; t < 1.0 && output.command.omega == 0.0; t += kControlPeriod)
  {
    output = controller.update(coasted, t);
    ASSERT_FALSE(output.goal_reached) << "t = " << t;
  }
  EXPECT_EQ(output.phase, ControlPhase::kAlign);
  EXPECT_GT(output.command.omega, 0.0) << "no turn back towards the goal heading";
  // Closing the loop from there, it reaches the goal inside the tolerance.
  const ClosedLoopRun run = simulate(controller, coasted, 5.0, t);
  EXPECT_TRUE(run.outputs.back().goal_reached);
  EXPECT_LT(std::abs(angleDifference(run.final_pose.theta, goal.theta)), params.yaw_tolerance);

  // At rest between half the tolerance and the tolerance: reached, no turn.
  MotionController inside(params);
  inside.setGoal(goal);
  inside.update({0.0, 0.0, 0.01}, 0.0);
  output = ControllerOutput{};
  for (t = kControlPeriod; t < 1.0 && !output.goal_reached; t += kControlPeriod)
  {
    output = inside.update({0.0, 0.0, 0.02}, t);
    EXPECT_EQ(output.command.omega, 0.0) << "t = " << t;
  }
  EXPECT_TRUE(output.goal_reached);
}

TEST(Arrival, ALargeFinalTurnTakesLittleMoreThanItsLimitsRequire)
{
  // At the goal's position, 2.6 rad off its heading: only the turn is left.
  const ControllerParams params = pointParams(ControlMode::kPointToPoint, 0.02, 0.03);
  const double turn = 2.6;
  const double rate = params.limits.max_angular_speed;
  const double acceleration = params.limits.acceleration.max_angular;
  // Rest to rest at the rate limit and the acceleration limit: the time-optimal turn.
  const double fastest = turn / rate + rate / acceleration;
  MotionController controller(params);
  const Pose2D goal{0.0, 0.0, 0.0};
  controller.setGoal(goal);
  const ClosedLoopRun run = simulate(controller, {0.0, 0.0, turn}, 2.0 * fastest);
  std::size_t stop = 1;
  while (stop < run.outputs.size() && run.outputs[stop].command.omega != 0.0)
    ++stop;
  ASSERT_LT(stop, run.outputs.size()) << "the turn did not stop";
  // The linear law omega = k_alpha e took 1.2 times as long: most of it in its exponential tail.
  EXPECT_LT(stop * kControlPeriod, 1.1 * fastest);
  for (const Pose2D& pose : run.poses)
    EXPECT_GT(pose.theta, -0.5 * params.yaw_tolerance) << "the turn overshot the goal heading";
  EXPECT_TRUE(run.outputs.back().goal_reached);
  EXPECT_LT(std::abs(angleDifference(run.final_pose.theta, goal.theta)), params.yaw_tolerance);
}

// --- Lyapunov (SPEC §4.2) ----------------------------------------------------------------------

TEST(Lyapunov, VNeverIncreasesAlongTheClosedLoop)
{
  // The bare law with the speed limits (a positive common scaling of (v, omega) only scales
  // dV/dt), integrated exactly over each control period, until the robot is within 1 mm.
  constexpr double kRounding = 1e-12;
  const LyapunovGains gains;
  const TwistLimits limits;
  const Pose2D goal{0.0, 0.0, 0.0};
  for (const Pose2D& start : startPosesAround())
  {
    Pose2D pose = start;
    double previous_v = lyapunovFunction(polarError(pose, goal, DriveDirection::kForward));
    int cycles = 0;
    for (; cycles < 5000; ++cycles)
    {
      const PolarError error = polarError(pose, goal, DriveDirection::kForward);
      if (error.rho < kMillimetre)
        break;
      pose = integrateUnicycle(pose, limitSpeed(lyapunovLaw(error, gains), limits), kControlPeriod);
      const double v = lyapunovFunction(polarError(pose, goal, DriveDirection::kForward));
      EXPECT_LE(v, previous_v + kRounding)
          << "cycle " << cycles << " from " << start.x << ", " << start.y << ", " << start.theta;
      previous_v = v;
    }
    EXPECT_LT(cycles, 5000) << "did not converge from " << start.x << ", " << start.y;
  }
}

TEST(Lyapunov, ControllerReachesPositionThenTurnsToTheGoalHeading)
{
  const Pose2D goal{0.5, 0.5, -M_PI / 2.0};
  for (const Pose2D& offset : startPosesAround())
  {
    MotionController controller(pointParams(ControlMode::kLyapunov, kMillimetre, kTenthDegree));
    controller.setGoal(goal);
    const Pose2D start{goal.x + offset.x, goal.y + offset.y, offset.theta};
    const ClosedLoopRun run = simulate(controller, start, 40.0);
    EXPECT_TRUE(run.outputs.back().goal_reached);
    EXPECT_LT(distance(run.final_pose, goal), kMillimetre);
    EXPECT_LT(std::abs(angleDifference(run.final_pose.theta, goal.theta)), kTenthDegree);
  }
}

// --- Tracking (SPEC §4.3) ----------------------------------------------------------------------

/// Largest position error to the reference over the cycles in [from, to) of a tracking run.
double maxTrackingError(const ClosedLoopRun& run, double from, double to)
{
  double worst = 0.0;
  for (std::size_t i = 0; i < run.outputs.size(); ++i)
  {
    const double t = i * kControlPeriod;
    if (t < from || t >= to || run.outputs[i].phase != ControlPhase::kTracking)
      continue;
    worst = std::max(worst, std::hypot(run.outputs[i].tracking.e1, run.outputs[i].tracking.e2));
  }
  return worst;
}

TEST(Tracking, CircleFromAnOffsetStartConvergesBelowAMillimetre)
{
  MotionController controller{ControllerParams()};
  const double duration = 40.0;
  auto circle = std::make_shared<CircleReference>(1.0, 0.3, duration);
  controller.setTrajectory(circle, 0.0, 0.0);
  const ClosedLoopRun run = simulate(controller, {-0.1, 0.15, 0.3}, duration - 1.0);
  EXPECT_GT(maxTrackingError(run, 0.0, 1.0), 0.1);  // it did start off the reference
  EXPECT_LT(maxTrackingError(run, 25.0, duration), kMillimetre);
}

TEST(Tracking, FigureEightAtHalfAMetrePerSecondConvergesBelowAMillimetre)
{
  MotionController controller{ControllerParams()};
  const double duration = 60.0;
  auto figure_eight = std::make_shared<FigureEightReference>(1.5, 0.5, duration);
  controller.setTrajectory(figure_eight, 0.0, 0.0);
  const ClosedLoopRun run = simulate(controller, {0.1, -0.1, M_PI / 4.0 + 0.3}, duration - 1.0);
  EXPECT_GT(maxTrackingError(run, 0.0, 1.0), 0.1);
  EXPECT_LT(maxTrackingError(run, 30.0, duration), kMillimetre);
}

TEST(Tracking, TurnsInPlaceFirstAndShiftsTheClockByTheTurn)
{
  ControllerParams params;
  MotionController controller(params);
  auto line = std::make_shared<StraightReference>(2.0, 8.0);
  controller.setTrajectory(line, 0.0, 0.0);
  const Pose2D start{0.0, 0.0, 2.5};  // facing almost backwards
  const ClosedLoopRun run = simulate(controller, start, 20.0);
  ASSERT_EQ(run.outputs.front().phase, ControlPhase::kTurnToStart);
  std::size_t first_tracking = 0;
  while (first_tracking < run.outputs.size() &&
         run.outputs[first_tracking].phase == ControlPhase::kTurnToStart)
  {
    EXPECT_EQ(run.outputs[first_tracking].command.v, 0.0);  // a turn in place
    EXPECT_LT(distance(run.poses[first_tracking], start), 1e-12);
    ++first_tracking;
  }
  ASSERT_LT(first_tracking, run.outputs.size());
  EXPECT_GT(first_tracking, 10u);  // the turn took a while ...
  // ... and the reference waited for it: tracking starts at the trajectory's t = 0.
  const ControllerOutput& first = run.outputs[first_tracking];
  EXPECT_NEAR(first.reference.pose.x, 0.0, 1e-12);
  EXPECT_LT(std::abs(angleDifference(run.poses[first_tracking].theta, 0.0)), params.yaw_tolerance);
}

/// A reference along the heading `heading` from the origin (a turned StraightReference).
class TurnedLine : public ReferenceTrajectory
{
public:
  TurnedLine(double heading, double length, double duration)
      : heading_(heading), line_(length, duration)
  {
  }
  double duration() const override { return line_.duration(); }
  ReferenceState at(double t) const override
  {
    ReferenceState state = line_.at(t);
    const double along = state.pose.x;
    state.pose = {along * std::cos(heading_), along * std::sin(heading_), heading_};
    return state;
  }

private:
  double heading_;
  StraightReference line_;
};

TEST(Tracking, ATrajectoryFromRestWhileStillTurningBrakesTheTurnFirst)
{
  // The robot turns in place at full rate from 2.5 rad towards a first trajectory's start
  // heading of 0; a second trajectory from rest arrives as the robot's heading passes its start
  // heading of 1.2 rad, well within start_turn_threshold, but turning at over 1.5 rad/s.
  constexpr double kSecondHeading = 1.2;
  ControllerParams params;
  MotionController controller(params);
  controller.setTrajectory(std::make_shared<StraightReference>(2.0, 8.0), 0.0, 0.0);
  Pose2D pose{0.0, 0.0, 2.5};
  ControllerOutput output;
  int cycle = 0;
  for (; cycle < 500 && pose.theta > kSecondHeading; ++cycle)
  {
    output = controller.update(pose, cycle * kControlPeriod);
    pose = integrateUnicycle(pose, output.command, kControlPeriod);
  }
  ASSERT_LT(output.command.omega, -1.5) << "the turn was not that fast there";
  // 1 m in 3 s: 0.67 m/s^2 from rest, up to 0.5 m/s, as the generator's plans.
  controller.setTrajectory(std::make_shared<TurnedLine>(kSecondHeading, 1.0, 3.0),
                           cycle * kControlPeriod, kSecondHeading);
  output = controller.update(pose, cycle * kControlPeriod);
  EXPECT_EQ(output.phase, ControlPhase::kTurnToStart) << "it tracked while still turning";
  double largest_cross_error = 0.0;
  for (++cycle; cycle < 1000; ++cycle)
  {
    pose = integrateUnicycle(pose, output.command, kControlPeriod);
    output = controller.update(pose, cycle * kControlPeriod);
    if (output.phase == ControlPhase::kTracking)
      largest_cross_error = std::max(largest_cross_error, std::abs(output.tracking.e2));
  }
  // Tracked from rest on the start heading, the line is followed within a millimetre; tracked
  // off with the turn still swinging on (0.5 rad past it), the robot strayed 63 mm.
  EXPECT_LT(largest_cross_error, 0.005);
}

/// The rest of another reference from `offset` on: what the trajectory generator fits from the
/// reference's state at a hand-over time (here exactly the same motion, marked by a y offset
/// of kMark so the test can tell which trajectory the reference comes from).
class ContinuedReference : public ReferenceTrajectory
{
public:
  static constexpr double kMark = 1e-9;
  ContinuedReference(std::shared_ptr<const ReferenceTrajectory> base, double offset)
      : base_(std::move(base)), offset_(offset)
  {
  }
  double duration() const override { return base_->duration() - offset_; }
  ReferenceState at(double t) const override
  {
    ReferenceState state = base_->at(offset_ + t);
    state.pose.y += kMark;
    return state;
  }

private:
  std::shared_ptr<const ReferenceTrajectory> base_;
  double offset_;
};

/// A controller tracking a 4 m line along +x over 16 s from the robot's pose at the origin: the
/// start of the tests of a new trajectory arriving while it tracks.
class TrackingALine : public ::testing::Test
{
protected:
  TrackingALine() { controller.setTrajectory(line, 0.0, 0.0); }

  MotionController controller{ControllerParams()};
  std::shared_ptr<StraightReference> line = std::make_shared<StraightReference>(4.0, 16.0);
  Pose2D pose{0.0, 0.0, 0.0};
};

TEST_F(TrackingALine, ANewTrajectoryWhileTrackingTakesOverAtItsStartTimeWithoutAJump)
{
  const double handover = 4.1;  // the new trajectory arrives at 4.0 and starts at 4.1
  double previous_x = 0.0;
  for (int cycle = 0; cycle < 400; ++cycle)
  {
    const double time = cycle * kControlPeriod;
    if (cycle == 200)
      controller.setTrajectory(std::make_shared<ContinuedReference>(line, handover), handover, 0.0);
    const ControllerOutput output = controller.update(pose, time);
    ASSERT_EQ(output.phase, ControlPhase::kTracking) << "cycle " << cycle;
    const bool on_new = output.reference.pose.y > 0.5 * ContinuedReference::kMark;
    EXPECT_EQ(on_new, time >= handover - 1e-9) << "cycle " << cycle << ", t = " << time;
    // The reference moves on continuously: it is the old line's state at every cycle.
    EXPECT_NEAR(output.reference.pose.x, line->at(time).pose.x, 1e-9) << "cycle " << cycle;
    if (cycle > 0)
      EXPECT_LE(output.reference.pose.x - previous_x, 0.5 * kControlPeriod) << "cycle " << cycle;
    previous_x = output.reference.pose.x;
    pose = integrateUnicycle(pose, output.command, kControlPeriod);
  }
}

TEST_F(TrackingALine, ARobotWhoseReferenceIsHeldOnlyTurnsInPlace)
{
  int cycle = 0;
  const auto step = [&]
  {
    const ControllerOutput output = controller.update(pose, cycle * kControlPeriod);
    pose = integrateUnicycle(pose, output.command, kControlPeriod);
    ++cycle;
    return output;
  };
  while (cycle < 100)
    step();
  // The obstacle check holds the reference (a cap of 0, every cycle) until its clock stops.
  ControllerOutput output;
  double reference_x = -1.0;
  while (cycle < 200 && output.reference.pose.x != reference_x)
  {
    reference_x = output.reference.pose.x;
    controller.setReferenceSpeedCap(0.0, 0.5);
    output = step();
  }
  ASSERT_LT(cycle, 200) << "the reference was not held";
  // The robot 0.15 m beyond its reference, turned a quarter: the law alone would turn it and
  // back it up there.
  pose = {output.reference.pose.x + 0.15, 0.05, M_PI / 2.0};
  const Pose2D held = pose;
  for (int k = 0; k < 100; ++k)
  {
    controller.setReferenceSpeedCap(0.0, 0.5);
    output = step();
    ASSERT_EQ(output.command.v, 0.0) << "cycle " << cycle;
  }
  EXPECT_EQ(output.reference.pose.x, reference_x);
  EXPECT_NEAR(std::hypot(pose.x - held.x, pose.y - held.y), 0.0, 1e-12) << "the robot moved";
  EXPECT_GT(std::abs(angleDifference(pose.theta, held.theta)), 0.5) << "it did not turn";
  // Released, it drives to the reference again.
  double largest_speed = 0.0;
  for (int k = 0; k < 100; ++k)
  {
    controller.setReferenceSpeedCap(std::numeric_limits<double>::infinity(), 0.5);
    largest_speed = std::max(largest_speed, std::abs(step().command.v));
  }
  EXPECT_GT(largest_speed, 0.05);
}

TEST_F(TrackingALine, WithoutAPoseTheReferenceWaitsAndRestartsFromRest)
{
  ControllerOutput output;
  int cycle = 0;
  for (; cycle < 100; ++cycle)
  {
    output = controller.update(pose, cycle * kControlPeriod);
    pose = integrateUnicycle(pose, output.command, kControlPeriod);
  }
  const ReferenceState before = output.reference;
  ASSERT_GT(before.v, 0.1);
  // One second without a pose: the node sends zero, the robot stands.
  for (; cycle < 150; ++cycle)
    controller.holdWithoutPose(cycle * kControlPeriod);
  output = controller.update(pose, cycle * kControlPeriod);
  // The reference goes on from where it waited, from rest, not 1 s further down the line.
  EXPECT_NEAR(output.reference.pose.x, before.pose.x, 1e-3);
  EXPECT_LT(output.reference.v, 0.25 * before.v) << "it did not restart from rest";
  EXPECT_LE(std::abs(output.command.v),
            ControllerParams().limits.acceleration.max_linear * kControlPeriod + 1e-9);
  double largest_lag = 0.0;
  for (++cycle; cycle < 400; ++cycle)
  {
    pose = integrateUnicycle(pose, output.command, kControlPeriod);
    output = controller.update(pose, cycle * kControlPeriod);
    ASSERT_EQ(output.phase, ControlPhase::kTracking) << "cycle " << cycle;
    largest_lag = std::max(largest_lag, -output.tracking.e1);
  }
  EXPECT_LT(largest_lag, 0.01) << "the robot had to chase its reference";
  EXPECT_GT(output.reference.v, 0.9 * line->at(controller.trajectoryClock()).v);
}

/// Along +x from `x0` at the constant speed `speed` for `duration` [s].
class ConstantSpeedLine : public ReferenceTrajectory
{
public:
  ConstantSpeedLine(double x0, double speed, double duration)
      : x0_(x0), speed_(speed), duration_(duration)
  {
  }
  double duration() const override { return duration_; }
  ReferenceState at(double t) const override { return {{x0_ + speed_ * t, 0.0, 0.0}, speed_, 0.0}; }

private:
  double x0_, speed_, duration_;
};

// The obstacle check slows the reference to 5 cm/s; a new trajectory is handed over. Its speed
// is the reference's either way: one at the old trajectory's own speed keeps the slowed rate,
// one that starts at the slowed speed (a braking from it) runs at its own timing.
TEST_F(TrackingALine, TheSlowedReferenceSpeedCarriesOverToATrajectoryHandedOver)
{
  constexpr double kSlowed = 0.05;  // [m/s]
  for (const bool at_slowed_speed : {false, true})
  {
    SCOPED_TRACE(at_slowed_speed ? "starts at the slowed speed" : "starts at the own speed");
    MotionController tracker{ControllerParams()};
    tracker.setTrajectory(line, 0.0, 0.0);
    Pose2D robot{0.0, 0.0, 0.0};
    ControllerOutput output;
    int cycle = 0;
    for (; cycle < 300; ++cycle)
    {
      if (cycle >= 200)
        tracker.setReferenceSpeedCap(kSlowed, 0.5);
      output = tracker.update(robot, cycle * kControlPeriod);
      robot = integrateUnicycle(robot, output.command, kControlPeriod);
    }
    ASSERT_NEAR(output.reference.v, kSlowed, 1e-3) << "not slowed";
    const double start = cycle * kControlPeriod;
    const double clock = tracker.trajectoryClock() + tracker.trajectoryClockRate() * kControlPeriod;
    if (at_slowed_speed)
      tracker.setTrajectory(
          std::make_shared<ConstantSpeedLine>(line->at(clock).pose.x, kSlowed, 10.0), start, 0.0);
    else
      tracker.setTrajectory(std::make_shared<ContinuedReference>(line, clock), start, 0.0);
    tracker.setReferenceSpeedCap(kSlowed, 0.5);  // before the update, as the node does
    output = tracker.update(robot, start);
    ASSERT_EQ(output.phase, ControlPhase::kTracking);
    EXPECT_NEAR(output.reference.v, kSlowed, 1e-3) << "the reference speed jumped";
    EXPECT_NEAR(output.reference.pose.x, line->at(clock).pose.x, 1e-3);
  }
}

TEST_F(TrackingALine, ANewTrajectoryFromRestWhileTrackingStartsWithATurnInPlace)
{
  // The plan turns back: the generator starts it from rest, behind the robot; the controller
  // turns in place first instead of tracking a reference that points the other way.
  for (int cycle = 0; cycle < 200; ++cycle)
    pose = integrateUnicycle(pose, controller.update(pose, cycle * kControlPeriod).command,
                             kControlPeriod);
  // A line back along -x from where the robot is, starting at rest.
  class Back : public ReferenceTrajectory
  {
  public:
    explicit Back(double x) : x_(x) {}
    double duration() const override { return 8.0; }
    ReferenceState at(double t) const override
    {
      const double tau = std::min(std::max(t / 8.0, 0.0), 1.0);
      return {{x_ - 2.0 * (3 * tau * tau - 2 * tau * tau * tau), 0.0, M_PI},
              2.0 * 6.0 * tau * (1.0 - tau) / 8.0,
              0.0};
    }

  private:
    double x_;
  };
  controller.setTrajectory(std::make_shared<Back>(pose.x), 200 * kControlPeriod + 0.01, M_PI);
  bool turned = false;
  for (int cycle = 200; cycle < 260; ++cycle)
  {
    const ControllerOutput output = controller.update(pose, cycle * kControlPeriod);
    turned = turned || output.phase == ControlPhase::kTurnToStart;
    pose = integrateUnicycle(pose, output.command, kControlPeriod);
  }
  EXPECT_TRUE(turned);
}

TEST(Tracking, HandsOverToPointToPointAtTheEndAndSettlesAtTheFinalHeading)
{
  ControllerParams params;
  MotionController controller(params);
  const double final_heading = M_PI / 2.0;  // differs from the line's heading: a final turn
  auto line = std::make_shared<StraightReference>(2.0, 8.0);
  controller.setTrajectory(line, 0.0, final_heading);
  const ClosedLoopRun run = simulate(controller, {0.0, 0.05, 0.1}, 20.0);
  bool handed_over = false;
  for (std::size_t i = 0; i < run.outputs.size(); ++i)
  {
    const double t = i * kControlPeriod;
    if (t < 8.0 - 1e-9)
      EXPECT_EQ(run.outputs[i].phase, ControlPhase::kTracking) << "t = " << t;
    else if (run.outputs[i].phase == ControlPhase::kApproach ||
             run.outputs[i].phase == ControlPhase::kAlign)
      handed_over = true;
  }
  EXPECT_TRUE(handed_over);
  EXPECT_TRUE(run.outputs.back().goal_reached);
  EXPECT_LT(distance(run.final_pose, {2.0, 0.0, 0.0}), params.xy_tolerance);
  EXPECT_LT(std::abs(angleDifference(run.final_pose.theta, final_heading)), params.yaw_tolerance);
}

TEST(Tracking, TheLastCentimetresToTheEndDoNotTurnTheRobotAwayFromTheFinalHeading)
{
  // When the reference stops, the robot lags it by 12 mm and is a millimetre off the line (the
  // wheels' lag while braking). The point-to-point law would first turn it away from the final
  // heading there (its beta term curves the approach) and the final turn turn it back.
  const ControllerParams params;
  constexpr double kLag = 0.012;  // [m]
  for (const double final_heading : {M_PI / 2.0, -M_PI / 2.0, 2.5})
  {
    for (const double lateral : {-kMillimetre, kMillimetre})
    {
      MotionController controller(params);
      auto line = std::make_shared<StraightReference>(2.0, 8.0);
      controller.setTrajectory(line, 0.0, final_heading);
      for (double t = 0.0; t < line->duration() - 1e-9; t += kControlPeriod)
      {
        Pose2D pose = line->at(t).pose;
        pose.x -= kLag * t / line->duration();
        pose.y += lateral;
        controller.update(pose, t);
      }
      const Pose2D at_end{2.0 - kLag, lateral, 0.0};
      const ClosedLoopRun run = simulate(controller, at_end, 5.0, line->duration());
      ASSERT_EQ(run.outputs.front().phase, ControlPhase::kApproach);
      for (std::size_t i = 0; i < run.outputs.size(); ++i)
      {
        const double still_to_turn = angleDifference(final_heading, run.poses[i].theta);
        if (std::abs(still_to_turn) > params.yaw_tolerance)
          EXPECT_GE(run.outputs[i].command.omega * still_to_turn, 0.0)
              << "turned away from " << final_heading << " at cycle " << i << ", lateral "
              << lateral;
      }
      EXPECT_TRUE(run.outputs.back().goal_reached);
      // It still stops within the aim radius (half the tolerance) and inside the yaw tolerance.
      EXPECT_LT(distance(run.final_pose, {2.0, 0.0, 0.0}), 0.5 * params.xy_tolerance);
      EXPECT_LT(std::abs(angleDifference(run.final_pose.theta, final_heading)),
                params.yaw_tolerance);
    }
  }
}

TEST(Tracking, LateTrajectoryStartsWhenItArrives)
{
  // A trajectory stamped 5 s before the controller sees it starts from its beginning.
  MotionController controller{ControllerParams()};
  auto line = std::make_shared<StraightReference>(2.0, 8.0);
  controller.setTrajectory(line, 100.0, 0.0);
  const ControllerOutput output = controller.update({0.0, 0.0, 0.0}, 105.0);
  EXPECT_EQ(output.phase, ControlPhase::kTracking);
  EXPECT_NEAR(output.reference.pose.x, 0.0, 1e-12);
}

// --- Cancelling --------------------------------------------------------------------------------

TEST(MotionController, StopGivesZeroAtOnceAndNewTasksPreempt)
{
  MotionController controller(pointParams(ControlMode::kPointToPoint, 0.02, 0.03));
  controller.setGoal({3.0, 0.0, 0.0});
  ClosedLoopRun run = simulate(controller, {0.0, 0.0, 0.0}, 2.0);
  ASSERT_GT(run.outputs.back().command.v, 0.1);
  controller.stop();
  const ControllerOutput stopped = controller.update(run.final_pose, 2.0);
  EXPECT_EQ(stopped.command.v, 0.0);
  EXPECT_EQ(stopped.command.omega, 0.0);
  EXPECT_EQ(stopped.phase, ControlPhase::kIdle);
  EXPECT_FALSE(stopped.goal_reached);
  // A new goal behind preempts: it drives there.
  controller.setGoal({-1.0, 0.0, 0.0});
  run = simulate(controller, run.final_pose, 40.0, 2.02);
  EXPECT_TRUE(run.outputs.back().goal_reached);
  EXPECT_LT(distance(run.final_pose, {-1.0, 0.0, 0.0}), 0.02);
}

}  // namespace
}  // namespace diff_drive_nav
