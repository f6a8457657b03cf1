// rostest: the controller drives the simulated robot (simulator + motor_driver with the motor
// models and PI loops, started by sim.launch autonomy:=false) to its goals in each mode, within
// the default tolerances, and stays there; an empty trajectory stops it; unstable gains keep the
// node from starting. Every wait is bounded and waits for a condition.
#include <geometry_msgs/PoseStamped.h>
#include <gtest/gtest.h>

#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Log.h>
#include "node_process.h"
#include "wait_for.h"

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "diff_drive_nav/ControllerState.h"
#include "diff_drive_nav/core/angles.h"
#include "diff_drive_nav/core/spline_trajectory.h"
#include "diff_drive_nav/ros/conversions.h"
#include "diff_drive_nav/ros/trajectory_conversions.h"

namespace diff_drive_nav
{
namespace
{
/// The controller's log lines on /rosout, collected from the start of the test program (a
/// subscriber made within a test may connect only after the line it waits for was sent).
std::vector<std::string>& controllerLog()
{
  static std::vector<std::string> lines;
  return lines;
}

void onRosout(const rosgraph_msgs::Log::ConstPtr& log)
{
  if (log->name == "/controller")
    controllerLog().push_back(log->msg);
}

// The controller's default tolerances (config/controller.yaml), the acceptance criterion.
constexpr double kXyTolerance = 0.02;   // [m]
constexpr double kYawTolerance = 0.03;  // [rad]
// Tracking with the motor model and PI loops (the required target for the maximum error).
constexpr double kMaxTrackingError = 0.03;  // [m]
// At rest after the goal: how far the true pose may still move, over kStillMessages messages.
constexpr double kStillDistance = 0.002;  // [m]
constexpr double kStillYaw = 0.005;       // [rad]
constexpr int kStillMessages = 50;        // of ~ground_truth at 50 Hz: one second
constexpr double kGoalTimeout = 60.0;     // [s] wall time per goal
constexpr double kStartupTimeout = 30.0;  // [s]

class ControllerGoals : public ::testing::Test
{
protected:
  void SetUp() override
  {
    truth_subscriber_ =
        nh_.subscribe("simulator/ground_truth", 10, &ControllerGoals::onTruth, this);
    state_subscriber_ = nh_.subscribe("controller/state", 100, &ControllerGoals::onState, this);
    goal_publisher_ = nh_.advertise<geometry_msgs::PoseStamped>("controller/goal", 1);
    trajectory_publisher_ = nh_.advertise<Trajectory>("trajectory", 1);
    ASSERT_TRUE(waitFor([this] { return truth_count_ > 0; }, kStartupTimeout))
        << "no /simulator/ground_truth";
    ASSERT_TRUE(waitFor(
        [this]
        {
          return goal_publisher_.getNumSubscribers() > 0 &&
                 trajectory_publisher_.getNumSubscribers() > 0;
        },
        kStartupTimeout))
        << "the controller does not subscribe ~goal and /trajectory";
  }

  /// Spins until condition() holds or timeout wall seconds passed.
  bool waitFor(const std::function<bool()>& condition, double timeout)
  {
    return spinUntil(condition, timeout);
  }

  void onTruth(const nav_msgs::Odometry& msg)
  {
    truth_ = toPose2D(msg.pose.pose);
    truth_age_ = (ros::Time::now() - msg.header.stamp).toSec();
    ++truth_count_;
  }

  void onState(const ControllerState& msg)
  {
    state_ = msg;
    ++state_count_;
    if (!msg.goal_reached)
      unreached_stamp_ = msg.header.stamp;
    if (state_.phase == "tracking")
    {
      max_tracking_error_ = std::max(max_tracking_error_, std::hypot(msg.e1, msg.e2));
    }
  }

  /// Sets the controller's mode for the next task (it re-reads ~mode at each task).
  void setMode(const std::string& mode) { ros::param::set("controller/mode", mode); }

  /// Waits for a "reached" state of a task started at `since`, then for the robot to be still.
  /// After a state that did not say reached: the controller goes on saying "reached" for the last
  /// task until it takes the new one (and this test's clock may lag behind its own).
  void expectReached(const Pose2D& goal, const ros::Time& since, const std::string& mode)
  {
    const bool reached = waitFor(
        [&] {
          return state_.goal_reached && state_.header.stamp >= since && unreached_stamp_ >= since;
        },
        kGoalTimeout);
    ASSERT_TRUE(reached) << mode << ": goal (" << goal.x << ", " << goal.y << ", " << goal.theta
                         << ") not reached; last phase " << state_.phase << ", at (" << truth_.x
                         << ", " << truth_.y << ", " << truth_.theta << ")";
    EXPECT_EQ(state_.mode, mode);
    EXPECT_EQ(state_.phase, "reached");
    EXPECT_EQ(state_.v, 0.0);
    EXPECT_EQ(state_.omega, 0.0);

    // No creeping: over the next second the true pose stays put, within the tolerances.
    const int first = truth_count_;
    const Pose2D at_reached = truth_;
    ASSERT_TRUE(waitFor([&] { return truth_count_ >= first + kStillMessages; }, 10.0));
    EXPECT_LT(std::hypot(truth_.x - at_reached.x, truth_.y - at_reached.y), kStillDistance);
    EXPECT_LT(std::abs(angleDifference(truth_.theta, at_reached.theta)), kStillYaw);
    EXPECT_LT(std::hypot(truth_.x - goal.x, truth_.y - goal.y), kXyTolerance) << mode;
    EXPECT_LT(std::abs(angleDifference(truth_.theta, goal.theta)), kYawTolerance) << mode;
  }

  void driveToGoal(const Pose2D& goal, const std::string& mode)
  {
    setMode(mode);
    geometry_msgs::PoseStamped msg;
    msg.header.frame_id = "map";
    msg.header.stamp = ros::Time::now();
    msg.pose = toPoseMsg(goal);
    const ros::Time sent = ros::Time::now();
    goal_publisher_.publish(msg);
    expectReached(goal, sent, mode);
  }

  /// A rest-to-rest spline from the robot's position through `waypoints`, timed at `speed`.
  Trajectory trajectoryThrough(const std::vector<Eigen::Vector2d>& waypoints, double speed,
                               double final_heading)
  {
    std::vector<Eigen::Vector2d> points{{truth_.x, truth_.y}};
    points.insert(points.end(), waypoints.begin(), waypoints.end());
    std::vector<double> times{0.0};
    for (std::size_t i = 1; i < points.size(); ++i)
      times.push_back(times.back() + (points[i] - points[i - 1]).norm() / speed);
    return toMsg(fitRestToRestTrajectory(times, points, final_heading), "map", ros::Time::now());
  }

  /// Drives a latched /trajectory (as the generator publishes it), then elsewhere, then starts a
  /// controller of its own under the same name (the master shuts the running one down) with
  /// `extra_args`: the new process must refuse the latched trajectory with a reason containing
  /// `reason`, leave the robot where it is and take the next task. Returns the new process, which
  /// runs until the caller drops it.
  std::unique_ptr<NodeProcess> expectRestartRefusesTheLatchedTrajectory(
      const std::vector<std::string>& extra_args, const std::string& reason)
  {
    setMode("tracking");
    trajectory_publisher_.shutdown();
    ros::Publisher latched = nh_.advertise<Trajectory>("trajectory", 1, true);
    EXPECT_TRUE(waitFor([&] { return latched.getNumSubscribers() > 0; }, kStartupTimeout));
    const ros::Time sent = ros::Time::now();
    latched.publish(trajectoryThrough({{2.2, 1.6}}, 0.3, 0.0));
    expectReached({2.2, 1.6, 0.0}, sent, "tracking");
    // Elsewhere, so that a replay of the trajectory would have to drive.
    driveToGoal({1.5, 1.2, M_PI / 2.0}, "point_to_point");
    setMode("tracking");

    // The restarted node's own output, read from its first line: a /rosout subscription connects
    // to the new node only after it has advertised, and it may refuse the latched trajectory (and
    // log it) before that connection is up.
    const std::string output_file =
        (std::filesystem::temp_directory_path() /
         ("restarted_controller_" + std::to_string(::getpid()) + ".log"))
            .string();
    const auto refusal = [&]
    {
      const std::string output = NodeProcess::readFile(output_file);
      const std::size_t at = output.find("/controller: /trajectory refused");
      return at == std::string::npos ? std::string()
                                     : output.substr(at, output.find('\n', at) - at);
    };
    const Pose2D rest = truth_;
    std::vector<std::string> argv{CONTROLLER_EXECUTABLE, "__name:=controller"};
    argv.insert(argv.end(), extra_args.begin(), extra_args.end());
    auto restarted = std::make_unique<NodeProcess>(argv, output_file);
    EXPECT_TRUE(restarted->started());
    const auto moved = [&] { return std::hypot(truth_.x - rest.x, truth_.y - rest.y) > 0.05; };
    EXPECT_TRUE(waitFor([&] { return !refusal().empty() || moved(); }, kGoalTimeout))
        << "the restarted controller neither refused the latched trajectory nor drove; its "
           "output:\n"
        << NodeProcess::readFile(output_file);
    EXPECT_FALSE(refusal().empty()) << "the restarted controller replayed the latched trajectory";
    EXPECT_NE(refusal().find(reason), std::string::npos) << refusal();
    // And the robot stays where it is, over the next second of ground truth.
    const int first = truth_count_;
    EXPECT_TRUE(waitFor([&] { return truth_count_ >= first + kStillMessages; }, 10.0));
    EXPECT_LT(std::hypot(truth_.x - rest.x, truth_.y - rest.y), kStillDistance);
    EXPECT_LT(std::abs(angleDifference(truth_.theta, rest.theta)), kStillYaw);

    // The restarted controller takes the next task.
    EXPECT_TRUE(waitFor([&] { return goal_publisher_.getNumSubscribers() > 0; }, kStartupTimeout));
    driveToGoal({2.0, 1.0, 0.0}, "point_to_point");
    std::remove(output_file.c_str());
    return restarted;
  }

  ros::NodeHandle nh_;
  ros::Subscriber truth_subscriber_;
  ros::Subscriber state_subscriber_;
  ros::Publisher goal_publisher_;
  ros::Publisher trajectory_publisher_;
  Pose2D truth_;
  /// How old the last ~ground_truth was when it came, by this node's clock (wall time here) [s].
  double truth_age_ = 0.0;
  int truth_count_ = 0;
  ControllerState state_;
  ros::Time unreached_stamp_;  ///< Of the last ~state that did not say goal_reached
  int state_count_ = 0;
  double max_tracking_error_ = 0.0;
};

// Goals in the default map's south-west room (free within x 0.2..3.8, y 0.2..2.6 for the robot).

TEST_F(ControllerGoals, PointToPointReachesGoalsAheadAndBehind)
{
  driveToGoal({2.5, 1.2, M_PI / 2.0}, "point_to_point");
  driveToGoal({1.5, 1.0, 0.0}, "point_to_point");  // behind: it reverses
}

TEST_F(ControllerGoals, LyapunovReachesGoalsThenTurnsToTheirHeading)
{
  driveToGoal({2.8, 2.0, M_PI}, "lyapunov");
  driveToGoal({1.2, 1.5, -M_PI / 2.0}, "lyapunov");
}

TEST_F(ControllerGoals, TrackingFollowsATrajectoryAndSettlesAtItsEnd)
{
  setMode("tracking");
  const double final_heading = M_PI;
  // Starts away from the robot's heading: the controller turns in place first.
  const Trajectory trajectory =
      trajectoryThrough({{2.0, 2.2}, {3.0, 1.5}, {2.0, 0.8}}, 0.3, final_heading);
  max_tracking_error_ = 0.0;
  const ros::Time sent = ros::Time::now();
  trajectory_publisher_.publish(trajectory);
  const Pose2D goal{2.0, 0.8, final_heading};
  expectReached(goal, sent, "tracking");
  EXPECT_LT(max_tracking_error_, kMaxTrackingError);
  RecordProperty("max_tracking_error_mm", std::to_string(1e3 * max_tracking_error_));
}

TEST_F(ControllerGoals, PointToPointFollowsTheWaypointsOfATrajectory)
{
  // In a point mode a /trajectory is driven waypoint by waypoint (SPEC 5: "point-to-point ...
  // through given points"), ending at the last one with the final heading.
  setMode("point_to_point");
  const double final_heading = M_PI / 2.0;
  const Trajectory trajectory = trajectoryThrough({{2.2, 1.0}, {2.6, 1.8}}, 0.3, final_heading);
  const ros::Time sent = ros::Time::now();
  trajectory_publisher_.publish(trajectory);
  expectReached({2.6, 1.8, final_heading}, sent, "point_to_point");
}

TEST_F(ControllerGoals, EmptyTrajectoryStopsTheRobot)
{
  setMode("tracking");
  trajectory_publisher_.publish(trajectoryThrough({{3.0, 1.0}, {3.0, 2.2}}, 0.3, 0.0));
  ASSERT_TRUE(waitFor([this] { return state_.phase == "tracking" && std::abs(state_.v) > 0.1; },
                      kGoalTimeout))
      << "the robot did not start tracking";
  Trajectory empty;
  empty.header.frame_id = "map";
  empty.header.stamp = ros::Time::now();
  trajectory_publisher_.publish(empty);
  ASSERT_TRUE(waitFor([this] { return state_.phase == "idle"; }, 5.0));
  EXPECT_FALSE(state_.goal_reached);
  // The robot comes to rest: over one second of ground truth, after the motors spun down.
  int first = truth_count_;
  ASSERT_TRUE(waitFor([&] { return truth_count_ >= first + kStillMessages; }, 10.0));
  first = truth_count_;
  const Pose2D stopped = truth_;
  ASSERT_TRUE(waitFor([&] { return truth_count_ >= first + kStillMessages; }, 10.0));
  EXPECT_LT(std::hypot(truth_.x - stopped.x, truth_.y - stopped.y), kStillDistance);
}

TEST(ControllerStartup, RefusesUnstableGainsAndNamesTheCondition)
{
  // A second controller with k_beta > 0 must exit with status 1 and say why. The executable's
  // path comes from CMake (CONTROLLER_EXECUTABLE): rosrun's search of the package folder is
  // ambiguous when build trees sit inside it.
  const std::string command = std::string("timeout 60 ") + CONTROLLER_EXECUTABLE +
                              " __name:=unstable_controller _k_beta:=0.5 cmd_vel:=unstable_cmd_vel"
                              " 2>&1";
  FILE* process = popen(command.c_str(), "r");
  ASSERT_NE(process, nullptr);
  std::string output;
  std::array<char, 256> buffer{};
  while (fgets(buffer.data(), buffer.size(), process) != nullptr)
    output += buffer.data();
  const int status = pclose(process);
  ASSERT_TRUE(WIFEXITED(status)) << output;
  EXPECT_EQ(WEXITSTATUS(status), 1) << output;
  EXPECT_NE(output.find("k_beta = 0.5: must be < 0"), std::string::npos) << output;
}

TEST_F(ControllerGoals, TheSameTrajectoryAgainIsRefusedAsARepeatAndTheTaskGoesOn)
{
  // A /trajectory whose start is not after the last one accepted is a replay even while it is
  // still recent (within ~max_trajectory_age, 1 s): refused by name, the task under way goes on.
  setMode("tracking");
  Trajectory first = trajectoryThrough({{2.0, 1.5}}, 0.3, 0.0);
  // Starting 0.9 s from now: the repeat below is within the age limit for 1.9 s, so that it is
  // refused as a repeat, not as stale, on a loaded machine too.
  first.start_time += ros::Duration(0.9);
  const ros::Time sent = ros::Time::now();
  trajectory_publisher_.publish(first);
  ASSERT_TRUE(
      waitFor([&] { return state_.trajectory_stamp == first.header.stamp; }, kStartupTimeout))
      << "the trajectory was not taken";
  // The same trajectory sent again (a new header stamp, by which the state would show it taken).
  Trajectory again = first;
  again.header.stamp += ros::Duration(0.001);
  const std::size_t logged = controllerLog().size();
  trajectory_publisher_.publish(again);
  const auto refusal = [&]
  {
    for (std::size_t i = logged; i < controllerLog().size(); ++i)
      if (controllerLog()[i].find("/trajectory refused") != std::string::npos)
        return controllerLog()[i];
    return std::string();
  };
  ASSERT_TRUE(
      waitFor([&] { return !refusal().empty() || state_.trajectory_stamp == again.header.stamp; },
              kStartupTimeout))
      << "the repeat was neither refused nor taken";
  EXPECT_NE(refusal().find("a repeat"), std::string::npos) << refusal();
  expectReached({2.0, 1.5, 0.0}, sent, "tracking");
  EXPECT_EQ(state_.trajectory_stamp, first.header.stamp) << "the repeat was taken";
}

TEST_F(ControllerGoals, ANonFiniteGoalIsRefusedByNameAndTheRobotStaysPut)
{
  setMode("point_to_point");
  ASSERT_TRUE(waitFor([&] { return state_count_ > 0; }, kStartupTimeout)) << "no ~state";
  const Pose2D before = truth_;
  const std::size_t logged = controllerLog().size();
  geometry_msgs::PoseStamped msg;
  msg.header.frame_id = "map";
  msg.header.stamp = ros::Time::now();
  msg.pose = toPoseMsg({std::nan(""), 1.0, 0.0});
  goal_publisher_.publish(msg);
  const auto refused = [&]
  {
    for (std::size_t i = logged; i < controllerLog().size(); ++i)
      if (controllerLog()[i].find("goal ignored, it is not finite") != std::string::npos)
        return true;
    return false;
  };
  ASSERT_TRUE(waitFor(refused, kStartupTimeout)) << "no refusal of the NaN goal on /rosout";
  // Over the next second of ground truth the robot does not move.
  const int first = truth_count_;
  ASSERT_TRUE(waitFor([&] { return truth_count_ >= first + kStillMessages; }, 10.0));
  EXPECT_LT(std::hypot(truth_.x - before.x, truth_.y - before.y), kStillDistance);
  EXPECT_LT(std::abs(angleDifference(truth_.theta, before.theta)), kStillYaw);
  // And the next finite goal is reached.
  driveToGoal({1.6, 1.4, 0.0}, "point_to_point");
}

TEST_F(ControllerGoals, AfterAStallTheSimulatorsClockCatchesUpAndTheNextGoalIsReached)
{
  // The simulator stopped for 0.6 s (SIGSTOP; a large map's load stalls it as long) ran its
  // clock behind the wall clock for good: every pose came 0.57 s old, the controller held the
  // robot ("robot stopped"), and no later goal was reached. On wall time (controller_stall.test) it
  // now skips the stall: its stamps are fresh again (younger than half the controller's
  // pose_timeout of 0.5 s) and the next goal is reached.
  constexpr double kFresh = 0.25;  // [s]
  const int simulator = nodePid("/simulator");
  ASSERT_GT(simulator, 0) << "no pid for /simulator";
  ASSERT_TRUE(waitFor([&] { return truth_age_ < kFresh; }, kStartupTimeout))
      << "ground truth " << truth_age_ << " s old before the stall";
  ASSERT_EQ(::kill(simulator, SIGSTOP), 0);
  // The stall itself (the input, not a wait for a condition): 0.6 s of wall time.
  std::this_thread::sleep_for(std::chrono::milliseconds(600));
  ASSERT_EQ(::kill(simulator, SIGCONT), 0);
  const int after = truth_count_;
  EXPECT_TRUE(waitFor([&] { return truth_count_ > after + 10 && truth_age_ < kFresh; }, 10.0))
      << "ground truth still " << truth_age_ << " s old after the stall";
  driveToGoal({1.5, 1.5, 0.0}, "point_to_point");
}

// Last in this file: it replaces the launch file's controller by ones it starts itself.
TEST_F(ControllerGoals, RestartedControllerDoesNotReplayTheLatchedTrajectory)
{
  // A restarted controller took the latched /trajectory again and drove off.
  auto restarted = expectRestartRefusesTheLatchedTrajectory({}, "stale");
  // A restart within max_trajectory_age of the trajectory's start (a respawn while the simulated
  // clock waited for the dead node) took it too: the age does not tell a replay, the node's
  // start does.
  restarted = expectRestartRefusesTheLatchedTrajectory({"_max_trajectory_age:=600"},
                                                       "before this node started");
}

}  // namespace
}  // namespace diff_drive_nav

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_controller_goals");
  ros::NodeHandle nh;  // keeps the node alive across the tests
  const ros::Subscriber rosout = nh.subscribe("/rosout", 100, diff_drive_nav::onRosout);
  return RUN_ALL_TESTS();
}
