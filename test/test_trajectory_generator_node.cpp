// rostest of trajectory_generator: /plan in, /trajectory and ~path out.
#include <gtest/gtest.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Path.h>
#include <ros/master.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Log.h>
#include <tf2_ros/static_transform_broadcaster.h>

#include "node_process.h"

#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "diff_drive_nav/ControllerState.h"
#include "diff_drive_nav/Trajectory.h"
#include "diff_drive_nav/core/inflation.h"
#include "diff_drive_nav/ros/conversions.h"
#include "diff_drive_nav/ros/trajectory_conversions.h"
#include "diff_drive_nav/ros/trajectory_generator_node.h"
#include "wait_for.h"

namespace diff_drive_nav
{
namespace
{
/// Bounded wait for each reply of the node [s].
constexpr double kReplyTimeout = 10.0;
/// Positions travel as float64 and the spline interpolates them exactly.
constexpr double kPositionTolerance = 1e-9;
/// ~path stamps are ros::Time (nanoseconds).
constexpr double kStampTolerance = 1e-8;
/// The config file and the struct hold the same decimal literals.
constexpr double kSameLiteral = 0.0;
/// Attempts at a plan that needs the inflated map or a transform to have arrived first.
constexpr int kMapAttempts = 5;

struct Generator : testing::Test
{
  ros::NodeHandle nh;
  ros::Publisher plan_publisher = nh.advertise<nav_msgs::Path>("plan", 1, true);
  ros::Publisher map_publisher =
      nh.advertise<nav_msgs::OccupancyGrid>("prm_planner/inflated_map", 1, true);
  ros::Subscriber trajectory_subscriber =
      nh.subscribe("trajectory", 10, &Generator::onTrajectory, this);
  ros::Subscriber path_subscriber =
      nh.subscribe("trajectory_generator/path", 10, &Generator::onPath, this);
  std::vector<Trajectory> trajectories;
  std::vector<nav_msgs::Path> paths;

  void onTrajectory(const Trajectory& msg) { trajectories.push_back(msg); }
  void onPath(const nav_msgs::Path& msg) { paths.push_back(msg); }

  static bool waitFor(const std::function<bool()>& condition, double timeout = kReplyTimeout)
  {
    return spinUntil(condition, timeout);
  }

  /// Every test starts with the node connected both ways: a plan is stamped when it is made,
  /// and one made while the node was still starting (slow on a loaded machine) could be older
  /// than max_plan_age by the time it reaches the node, and refused as stale.
  void SetUp() override
  {
    ASSERT_TRUE(waitFor(
        [&]
        {
          return plan_publisher.getNumSubscribers() > 0 &&
                 trajectory_subscriber.getNumPublishers() > 0 &&
                 path_subscriber.getNumPublishers() > 0;
        }))
        << "trajectory_generator not connected to /plan, /trajectory and ~path";
  }

  /// Publishes a plan and waits for the trajectory and path it produces.
  bool send(const nav_msgs::Path& plan)
  {
    if (!waitFor([&] { return plan_publisher.getNumSubscribers() > 0; }))
      return false;
    const std::size_t trajectories_before = trajectories.size(), paths_before = paths.size();
    plan_publisher.publish(plan);
    return waitFor(
        [&] { return trajectories.size() > trajectories_before && paths.size() > paths_before; });
  }

  static nav_msgs::Path makePlan(const std::vector<Eigen::Vector2d>& points, double goal_yaw,
                                 const std::string& frame = "map")
  {
    nav_msgs::Path plan;
    plan.header.frame_id = frame;
    plan.header.stamp = ros::Time::now();
    for (const Eigen::Vector2d& point : points)
    {
      geometry_msgs::PoseStamped pose;
      pose.header = plan.header;
      pose.pose = toPoseMsg(Pose2D{point.x(), point.y(), 0.0});
      plan.poses.push_back(pose);
    }
    plan.poses.back().pose.orientation = quaternionFromYaw(goal_yaw);
    return plan;
  }

  /// The knots of the trajectory that hit the plan's points, in order.
  static void expectPassesInOrder(const SplineTrajectory& trajectory,
                                  const std::vector<Eigen::Vector2d>& points)
  {
    std::size_t next = 0;
    for (std::size_t knot = 0; knot <= trajectory.segmentCount() && next < points.size(); ++knot)
      if ((trajectory.waypoint(knot) - points[next]).norm() < kPositionTolerance)
        ++next;
    EXPECT_EQ(next, points.size()) << "plan point " << next << " is not a knot in order";
  }
};

/// The pose of frame `child` in map, stamped now, for a StaticTransformBroadcaster.
geometry_msgs::TransformStamped transformInMap(const std::string& child, const Pose2D& pose)
{
  geometry_msgs::TransformStamped transform;
  transform.header.stamp = ros::Time::now();
  transform.header.frame_id = "map";
  transform.child_frame_id = child;
  transform.transform = toTransformMsg(pose);
  return transform;
}

const std::vector<Eigen::Vector2d> kLPlan = {{1.0, 1.0}, {4.0, 1.0}, {4.0, 4.0}};

TEST_F(Generator, ConfigFileDefaultsEqualTheStructs)
{
  const TrajectoryGeneratorParams defaults;
  double value = 0.0;
  ASSERT_TRUE(ros::param::get("trajectory_generator/max_acceleration", value));
  EXPECT_NEAR(value, defaults.limits.max_acceleration, kSameLiteral);
  ASSERT_TRUE(ros::param::get("trajectory_generator/min_split_length", value));
  EXPECT_NEAR(value, defaults.corner_check.min_split_length, kSameLiteral);
  ASSERT_TRUE(ros::param::get("trajectory_generator/corner_clearance_margin", value));
  EXPECT_NEAR(value, defaults.corner_clearance_margin, kSameLiteral);
  ASSERT_TRUE(ros::param::get("trajectory_generator/path_sample_period", value));
  EXPECT_NEAR(value, defaults.path_sample_period, kSameLiteral);
  ASSERT_TRUE(ros::param::get("trajectory_generator/transform_timeout", value));
  EXPECT_NEAR(value, defaults.transform_timeout, kSameLiteral);
  ASSERT_TRUE(ros::param::get("trajectory_generator/max_plan_age", value));
  EXPECT_NEAR(value, defaults.max_plan_age, kSameLiteral);
  int rounds = 0;
  ASSERT_TRUE(ros::param::get("trajectory_generator/max_corner_rounds", rounds));
  EXPECT_EQ(rounds, defaults.corner_check.max_corner_rounds);
  std::string text;
  ASSERT_TRUE(ros::param::get("trajectory_generator/map_frame", text));
  EXPECT_EQ(text, defaults.map_frame);
  ASSERT_TRUE(ros::param::get("trajectory_generator/robot_frame", text));
  EXPECT_EQ(text, defaults.robot_frame);
  ASSERT_TRUE(ros::param::get("trajectory_generator/inflated_map_topic", text));
  EXPECT_EQ(text, defaults.inflated_map_topic);
}

TEST_F(Generator, PlanInTrajectoryAndPathOut)
{
  const std::vector<Eigen::Vector2d> points = {{0.0, 0.0}, {2.0, 0.0}, {2.0, 1.5}, {3.0, 2.0}};
  const nav_msgs::Path plan = makePlan(points, M_PI / 2.0);
  ASSERT_TRUE(send(plan));
  const Trajectory& msg = trajectories.back();
  EXPECT_EQ(msg.header.frame_id, "map");
  EXPECT_GE(msg.start_time.toSec(), plan.header.stamp.toSec());
  EXPECT_NEAR(msg.final_heading, M_PI / 2.0, kPositionTolerance);
  const SplineTrajectory trajectory = fromMsg(msg);
  ASSERT_FALSE(trajectory.empty());
  expectPassesInOrder(trajectory, points);
  EXPECT_NEAR(trajectory.evaluate(0.0).linear_speed, 0.0, kPositionTolerance);
  EXPECT_NEAR(trajectory.evaluate(trajectory.duration()).linear_speed, 0.0, kPositionTolerance);

  const nav_msgs::Path& path = paths.back();
  EXPECT_EQ(path.header.frame_id, "map");
  ASSERT_EQ(path.poses.size(),
            static_cast<std::size_t>(std::ceil(trajectory.duration() / 0.05)) + 1);
  const Pose2D first = toPose2D(path.poses.front().pose), last = toPose2D(path.poses.back().pose);
  EXPECT_NEAR(first.x, points.front().x(), kPositionTolerance);
  EXPECT_NEAR(first.y, points.front().y(), kPositionTolerance);
  EXPECT_NEAR(last.x, points.back().x(), kPositionTolerance);
  EXPECT_NEAR(last.y, points.back().y(), kPositionTolerance);
  for (std::size_t k = 0; k + 1 < path.poses.size(); ++k)
    EXPECT_NEAR((path.poses[k].header.stamp - msg.start_time).toSec(),
                0.05 * static_cast<double>(k), kStampTolerance);
  EXPECT_NEAR((path.poses.back().header.stamp - msg.start_time).toSec(), trajectory.duration(),
              kStampTolerance);
}

// Frame "shifted" at (1, 2) in map, turned by +90 degrees: a point (x, y) there is
// (1 - y, 2 + x) in map, and a yaw grows by pi / 2.
TEST_F(Generator, PlanInAnotherFrameIsTransformedToMap)
{
  tf2_ros::StaticTransformBroadcaster broadcaster;
  broadcaster.sendTransform(transformInMap("shifted", Pose2D{1.0, 2.0, M_PI / 2.0}));
  nav_msgs::Path plan = makePlan({{0.0, 0.0}, {1.0, 0.0}, {1.0, 1.0}}, 0.0, "shifted");
  bool transformed = false;
  // The static transform may reach the node after the first plan: retry a bounded number of times.
  for (int attempt = 0; attempt < kMapAttempts && !transformed; ++attempt)
  {
    plan.header.stamp = ros::Time::now();  // a plan older than max_plan_age would be refused
    ASSERT_TRUE(send(plan));
    transformed = !trajectories.back().knot_times.empty();
  }
  ASSERT_TRUE(transformed) << "no trajectory for a plan in frame 'shifted'";
  EXPECT_EQ(trajectories.back().header.frame_id, "map");
  expectPassesInOrder(fromMsg(trajectories.back()), {{1.0, 2.0}, {1.0, 3.0}, {0.0, 3.0}});
  EXPECT_NEAR(trajectories.back().final_heading, M_PI / 2.0, kPositionTolerance);
}

TEST_F(Generator, GoalWithoutOrientationSettlesAlongTheArrival)
{
  nav_msgs::Path plan = makePlan({{0.0, 0.0}, {0.0, 1.0}, {0.0, 2.5}}, 0.0);
  plan.poses.back().pose.orientation = geometry_msgs::Quaternion();  // all zeros (w too): no yaw
  ASSERT_TRUE(send(plan));
  EXPECT_NEAR(trajectories.back().final_heading, M_PI / 2.0, kPositionTolerance);
}

TEST_F(Generator, BadPlansCancelTheTrajectoryAndTheNodeKeepsRunning)
{
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<nav_msgs::Path> bad = {
      makePlan({{0.0, 0.0}, {1.0, 0.0}, {1.0, 0.0}, {2.0, 1.0}}, 0.0),  // repeated waypoint
      makePlan({{0.0, 0.0}, {nan, 0.0}, {2.0, 1.0}}, 0.0),              // NaN
      makePlan({{0.0, 0.0}}, 0.0),                                      // one waypoint
      makePlan({{0.0, 0.0}, {1.0, 0.0}}, 0.0, "odom"),                  // no transform
      makePlan(std::vector<Eigen::Vector2d>(100001, {0.0, 0.0}), 0.0),  // too long
      nav_msgs::Path(),                                                 // empty: stop
  };
  for (std::size_t i = 0; i < bad.size(); ++i)
  {
    ASSERT_TRUE(send(makePlan(kLPlan, 0.0))) << "case " << i;
    ASSERT_FALSE(trajectories.back().knot_times.empty()) << "case " << i;
    nav_msgs::Path plan = bad[i];
    if (!plan.poses.empty())
      plan.header.stamp = ros::Time::now();  // current: refused for its content, not its age
    ASSERT_TRUE(send(plan)) << "case " << i;
    EXPECT_TRUE(trajectories.back().knot_times.empty()) << "case " << i;
    EXPECT_TRUE(trajectories.back().x_coefficients.empty()) << "case " << i;
    EXPECT_TRUE(paths.back().poses.empty()) << "case " << i;
  }
}

/// The corridor map of the corner check's unit test: free only within 0.06 m of the L plan.
/// The rest is inflated zone, as in the planner's map (kOccupiedCell only on the walls
/// themselves, from which the node's check also keeps robot_radius + corner_clearance_margin).
nav_msgs::OccupancyGrid lCorridorMap()
{
  OccupancyGrid grid(250, 250, 0.02, Pose2D{0.0, 0.0, 0.0}, kInflatedCell);
  for (int row = 0; row < grid.height(); ++row)
    for (int col = 0; col < grid.width(); ++col)
    {
      double x = 0.0, y = 0.0;
      grid.cellCenter({col, row}, x, y);
      const bool first = std::abs(y - 1.0) <= 0.06 && x >= 0.94 && x <= 4.06;
      const bool second = std::abs(x - 4.0) <= 0.06 && y >= 0.94 && y <= 4.06;
      if (first || second)
        grid.set({col, row}, kFreeCell);
    }
  return toMsg(grid, "map", ros::Time::now());
}

TEST_F(Generator, CornerCheckKeepsTheTrajectoryInTheInflatedMap)
{
  const nav_msgs::OccupancyGrid map = lCorridorMap();
  ASSERT_TRUE(waitFor([&] { return map_publisher.getNumSubscribers() > 0; }));
  map_publisher.publish(map);
  const OccupancyGrid grid = fromMsg(map);
  // The map and the plan travel on different connections: retry until the node has the map.
  // The node adds knots along the long edges (densifyWaypoints, config defaults); the corner
  // check adds more.
  const std::size_t densified =
      densifyWaypoints(kLPlan, kDefaultKnotSpacing, kDefaultCornerLength).size();
  bool checked = false;
  for (int attempt = 0; attempt < kMapAttempts && !checked; ++attempt)
  {
    ASSERT_TRUE(send(makePlan(kLPlan, M_PI / 2.0)));
    checked = trajectories.back().knot_times.size() > densified;
  }
  ASSERT_TRUE(checked) << "no waypoint inserted at the corner";
  const SplineTrajectory trajectory = fromMsg(trajectories.back());
  expectPassesInOrder(trajectory, kLPlan);
  for (double t = 0.0; t <= trajectory.duration(); t += 0.001)
    ASSERT_TRUE(isFree(grid, trajectory.evaluate(t).position)) << "t = " << t;
}

/// The XML-RPC URI the master has for a node; empty when it has none.
std::string nodeUri(const std::string& node)
{
  XmlRpc::XmlRpcValue request, response, payload;
  request[0] = ros::this_node::getName();
  request[1] = node;
  if (!ros::master::execute("lookupNode", request, response, payload, false))
    return "";
  return static_cast<std::string>(payload);
}

/// The controller tracking `in_force`, its clock held at `clock` [s] and running at `rate`:
/// its ~state, published every control period for as long as the object lives.
class HeldReference
{
public:
  HeldReference(ros::NodeHandle& nh, const Trajectory& in_force, double clock, double rate)
      : publisher_(nh.advertise<ControllerState>("controller/state", 1))
  {
    state_.phase = "tracking";
    state_.trajectory_start = in_force.start_time;
    state_.trajectory_clock = clock;
    state_.trajectory_clock_rate = rate;
    state_.reference_v = rate * fromMsg(in_force).evaluate(clock).linear_speed;
    timer_ = nh.createWallTimer(ros::WallDuration(0.02),
                                [this](const ros::WallTimerEvent&) { publish(); });
  }
  bool connected() const { return publisher_.getNumSubscribers() > 0; }

private:
  void publish()
  {
    state_.header.stamp = ros::Time::now();
    publisher_.publish(state_);
  }
  ros::Publisher publisher_;
  ros::WallTimer timer_;
  ControllerState state_;
};

// The obstacle check held the robot before a post; its detour plan turned back from there. The
// generator took the held reference for one moving at the trajectory's own timing: it braked
// it along the trajectory into the post and started the detour from rest inside it.
TEST_F(Generator, APlanWhileTheReferenceIsHeldStartsFromRestWhereItWaits)
{
  const double held_clock = 2.0;  // mid-way along the straight line, cruising
  // 0.08: the obstacle check's creep once it has stopped the reference (4 cm/s of 0.5 m/s).
  for (const double rate : {0.0, 0.08, 1.0})
  {
    SCOPED_TRACE("clock rate " + std::to_string(rate));
    ASSERT_TRUE(send(makePlan({{0.0, 0.0}, {3.0, 0.0}}, 0.0)));
    const Trajectory in_force = trajectories.back();
    const Eigen::Vector2d held = fromMsg(in_force).evaluate(held_clock).position;
    HeldReference controller(nh, in_force, held_clock, rate);
    ASSERT_TRUE(waitFor([&] { return controller.connected(); }));
    waitFor([] { return false; }, 0.2);  // a few states reach the node
    // Back and to the side, from where the reference waits.
    ASSERT_TRUE(send(makePlan({held, held + Eigen::Vector2d(-1.0, 1.0)}, 0.0)));
    const SplineTrajectory next = fromMsg(trajectories.back());
    ASSERT_FALSE(next.empty());
    const TrajectoryPoint start = next.evaluate(0.0);
    if (rate < 1.0)
    {
      EXPECT_NEAR(start.linear_speed, 0.0, kPositionTolerance) << "not from rest";
      EXPECT_NEAR((start.position - held).norm(), 0.0, kPositionTolerance)
          << "not from where the reference waits";
      EXPECT_NEAR(
          (next.evaluate(next.duration()).position - (held + Eigen::Vector2d(-1.0, 1.0))).norm(),
          0.0, kPositionTolerance)
          << "not the plan";
    }
    else  // a moving reference brakes along the trajectory in force, ahead of the clock
    {
      EXPECT_GT(start.linear_speed, 0.4) << "a moving reference is not braked";
      EXPECT_GT(start.position.x(), held.x()) << "the braking does not start ahead";
      EXPECT_NEAR(start.position.y(), 0.0, kPositionTolerance) << "not along the line";
    }
  }
}

// A goal flood: a plan took 4 s to be laid while the robot drove on and reached the previous
// goal; started from rest where the robot had been, the controller drove it back there across
// a table's corner. After APlanWhileTheReferenceIsHeld (its plans start away from the origin,
// where this test puts the robot; the transform stays with this generator).
TEST_F(Generator, APlanFromRestAwayFromTheRobotIsRefused)
{
  tf2_ros::StaticTransformBroadcaster broadcaster;
  broadcaster.sendTransform(transformInMap("base_link", Pose2D{}));  // the robot at the origin
  // The transform reaches the node a little later: until it has, the plan is not refused.
  bool refused = false;
  for (int attempt = 0; attempt < kMapAttempts && !refused; ++attempt)
  {
    const std::size_t before = trajectories.size();
    plan_publisher.publish(makePlan({{1.0, 0.0}, {2.0, 0.0}}, 0.0));
    refused = !waitFor([&] { return trajectories.size() > before; }, 2.0);
    if (!refused)
      waitFor([] { return false; }, 1.0);  // time for the transform to arrive
  }
  EXPECT_TRUE(refused) << "a plan from rest 1 m from the robot was laid";
  ASSERT_TRUE(send(makePlan({{0.2, 0.0}, {2.0, 0.0}}, 0.0)))
      << "a plan from rest 0.2 m from the robot was refused";
  EXPECT_FALSE(trajectories.back().knot_times.empty());
}

// Last in this file but for BusyGenerator: it replaces the launch file's generator by one it
// starts itself.
TEST_F(Generator, RestartedGeneratorDoesNotReplayTheLatchedPlan)
{
  // A restarted generator took the latched /plan again and the robot drove off.
  const nav_msgs::Path old_plan = makePlan({{0.0, 0.0}, {1.0, 0.0}, {1.0, 1.0}}, 0.0);
  ASSERT_TRUE(send(old_plan));  // stays latched on plan_publisher
  const Trajectory executed = trajectories.back();
  ASSERT_FALSE(executed.knot_times.empty());
  double max_age = 0.0;
  ASSERT_TRUE(ros::param::get("trajectory_generator/max_plan_age", max_age));
  // The plan grows stale (as any plan executed to its end does).
  ASSERT_TRUE(waitFor([&] { return (ros::Time::now() - old_plan.header.stamp).toSec() > max_age; },
                      max_age + kReplyTimeout));

  std::vector<std::string> refusals;
  ros::Subscriber rosout = nh.subscribe<rosgraph_msgs::Log>(
      "/rosout", 100,
      [&](const rosgraph_msgs::Log::ConstPtr& log)
      {
        if (log->name == "/trajectory_generator" &&
            log->msg.find("plan on /plan refused") != std::string::npos)
          refusals.push_back(log->msg);
      });
  ASSERT_TRUE(waitFor([&] { return rosout.getNumPublishers() > 0; }));
  const std::string old_uri = nodeUri("/trajectory_generator");
  ASSERT_FALSE(old_uri.empty());
  NodeProcess restarted({TRAJECTORY_GENERATOR_EXECUTABLE, "__name:=trajectory_generator"});
  ASSERT_TRUE(restarted.started());
  // Trajectories other than the one already executed (the old node's latched copy).
  std::vector<Trajectory> replayed;
  ros::Subscriber after = nh.subscribe<Trajectory>("trajectory", 10,
                                                   [&](const Trajectory::ConstPtr& msg)
                                                   {
                                                     if (msg->start_time != executed.start_time)
                                                       replayed.push_back(*msg);
                                                   });
  // The restarted node is up once the master knows it under the name (a new URI).
  ASSERT_TRUE(
      waitFor([&] { return nodeUri("/trajectory_generator") != old_uri; }, 3 * kReplyTimeout))
      << "the restarted generator did not register";
  // Its refusal is logged once, and roscpp drops a /rosout message published before the
  // connection to this test's subscriber stands: the log is waited for but cannot be demanded.
  // What matters is asserted: no trajectory of the latched plan in the generator's reply time.
  waitFor([&] { return !refusals.empty() || !replayed.empty(); }, kReplyTimeout);
  EXPECT_TRUE(replayed.empty()) << "the restarted generator replayed the latched plan";
  if (!refusals.empty())
  {
    EXPECT_NE(refusals.front().find("stale"), std::string::npos) << refusals.front();
  }

  // The restarted generator serves the next plan.
  const nav_msgs::Path new_plan = makePlan({{0.0, 0.0}, {0.0, 1.0}, {1.0, 2.0}}, 0.0);
  plan_publisher.publish(new_plan);
  ASSERT_TRUE(waitFor([&] { return !replayed.empty(); })) << "no trajectory for a new plan";
  EXPECT_GE(replayed.front().start_time, new_plan.header.stamp);
  EXPECT_FALSE(replayed.front().knot_times.empty());

  // A restart soon after a plan, while it is still within max_plan_age (here made
  // longer than any restart takes, so that the age rule cannot be what refuses it): the plan
  // predates the new node and is not replayed either.
  ASSERT_TRUE(ros::param::has("trajectory_generator/max_plan_age"));
  ros::param::set("trajectory_generator/max_plan_age", 60.0);
  const std::string second_uri = nodeUri("/trajectory_generator");
  replayed.clear();
  NodeProcess again({TRAJECTORY_GENERATOR_EXECUTABLE, "__name:=trajectory_generator"});
  ASSERT_TRUE(again.started());
  ASSERT_TRUE(
      waitFor([&] { return nodeUri("/trajectory_generator") != second_uri; }, 3 * kReplyTimeout))
      << "the generator restarted again did not register";
  waitFor([&] { return !replayed.empty(); }, kReplyTimeout);
  EXPECT_TRUE(replayed.empty()) << "the generator restarted within max_plan_age replayed the plan";
  const nav_msgs::Path third_plan = makePlan({{0.0, 0.0}, {1.0, 0.0}, {2.0, 1.0}}, 0.0);
  plan_publisher.publish(third_plan);
  ASSERT_TRUE(waitFor([&] { return !replayed.empty(); })) << "no trajectory for the next plan";
  EXPECT_GE(replayed.front().start_time, third_plan.header.stamp);
  ros::param::set("trajectory_generator/max_plan_age", max_age);
}

/// A generator of its own whose plans in a frame without a transform yet wait up to
/// kBusyTransformTimeout for it: a plan the test keeps waiting is a plan that keeps the
/// generator busy (as a slow corner check under load does), for as long as the test wants.
constexpr double kBusyTransformTimeout = 6.0;
/// How long the test keeps each plan waiting [s]: longer than the braking's oldest accepted
/// ~state (2 s), so that a decision on the state of when the plan came is seen to be wrong.
constexpr double kBusyTime = 3.0;
/// The controller refuses a trajectory whose start is more than max_trajectory_age (1 s, its
/// configuration) in the past.
constexpr double kControllerMaxTrajectoryAge = 1.0;

struct BusyGenerator : Generator
{
  std::unique_ptr<NodeProcess> generator;
  void SetUp() override
  {
    generator = std::make_unique<NodeProcess>(
        std::vector<std::string>{TRAJECTORY_GENERATOR_EXECUTABLE, "__name:=trajectory_generator",
                                 "_transform_timeout:=" + std::to_string(kBusyTransformTimeout)});
    ASSERT_TRUE(generator->started());
    Generator::SetUp();
  }
};

// A loaded machine kept the generator 2.8 s in the corner check of a replan while the robot
// drove on at 0.5 m/s. The controller's ~state then waited behind the plan: the braking took
// it for too old, and the moving robot was handed the plan from rest where it had been, 1.4 m
// back; it drove back into a wall. Last in this file with the test above: it replaces the
// launch file's generator by one it starts itself.
TEST_F(BusyGenerator, APlanThatKeptTheGeneratorBusyIsDecidedOnTheStateAfterIt)
{
  tf2_ros::StaticTransformBroadcaster broadcaster;
  const double held_clock = 2.0;  // cruising along the straight line
  // Turning back: the moving reference brakes. Ahead: it is handed over.
  const std::vector<Eigen::Vector2d> next_points = {{-1.0, 1.0}, {1.0, 0.3}};
  for (std::size_t i = 0; i < next_points.size(); ++i)
  {
    SCOPED_TRACE("next plan to " + std::to_string(next_points[i].x()) + ", " +
                 std::to_string(next_points[i].y()) + " from the reference");
    ASSERT_TRUE(send(makePlan({{0.0, 0.0}, {3.0, 0.0}}, 0.0)));
    const Trajectory in_force = trajectories.back();
    const Eigen::Vector2d held = fromMsg(in_force).evaluate(held_clock).position;
    HeldReference controller(nh, in_force, held_clock, 1.0);
    ASSERT_TRUE(waitFor([&] { return controller.connected(); }));
    waitFor([] { return false; }, 0.2);  // a few states reach the node
    const std::string frame = "late_" + std::to_string(i);
    const std::size_t before = trajectories.size();
    plan_publisher.publish(makePlan({held, held + next_points[i]}, 0.0, frame));
    waitFor([] { return false; }, kBusyTime);  // the generator waits for the transform
    EXPECT_EQ(trajectories.size(), before) << "the generator did not wait for the plan's frame";
    broadcaster.sendTransform(transformInMap(frame, Pose2D{}));
    ASSERT_TRUE(waitFor([&] { return trajectories.size() > before; }))
        << "no trajectory after the plan's transform came";
    const Trajectory& reply = trajectories[before];
    EXPECT_LT((ros::Time::now() - reply.start_time).toSec(), kControllerMaxTrajectoryAge)
        << "it starts where the plan came, " << (ros::Time::now() - reply.start_time).toSec()
        << " s ago: the controller refuses it as stale";
    const TrajectoryPoint start = fromMsg(reply).evaluate(0.0);
    EXPECT_GT(start.linear_speed, 0.4) << "the moving reference starts a plan from rest";
    EXPECT_GT(start.position.x(), held.x()) << "not from where the reference is by then";
    EXPECT_LT((start.position - held).norm(), 0.5) << "not from the reference";
    if (i == 0)  // the plan from rest follows the braking
    {
      EXPECT_TRUE(waitFor([&] { return trajectories.size() > before + 1; }))
          << "no plan from rest after the braking";
    }
  }
}

}  // namespace
}  // namespace diff_drive_nav

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_trajectory_generator_node");
  ros::NodeHandle nh;  // keeps the node alive across the tests
  return RUN_ALL_TESTS();
}
