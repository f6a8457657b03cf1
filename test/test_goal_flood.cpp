// rostest: a flood of goals, 10^4 per second, on /move_base_simple/goal and on the
// move_base action's goal topic, against sim.launch on the default map.
//
// Each flood is two rounds of kFloodRate x kFloodSeconds goals paced at kFloodRate (wall time);
// its goals alternate between two free points and its last one is a third. move_base must warn
// (throttled, on /rosout) naming the topic and the flood; its threads must stay bounded
// throughout (at most one planning thread: before the fix every accepted goal started one); the
// second round must add less than kMaxRssGrowthKb to the peak resident memory of the first,
// beyond what the statuses it held more than the first explain (a leak per goal would add as
// much again); the robot must come to rest without collision, and the last goal, sent once more,
// be reached. Waits are bounded.
//
// Why the held statuses: actionlib keeps every goal's status for its status_list_timeout (5 s
// of ROS time) after the goal ended, and a round lasts less than that on the clock (2 s of wall
// time, at most 4 s of ROS time at sim.launch's real_time_factor 2), so each round holds every
// goal move_base took in it. How many it takes depends on how much of the 2 cores it gets: on a
// loaded machine one round can take twice the goals of the other, and hold their memory.
#include <actionlib/client/simple_action_client.h>
#include <actionlib_msgs/GoalStatusArray.h>
#include <geometry_msgs/PoseStamped.h>
#include <gtest/gtest.h>
#include <move_base_msgs/MoveBaseAction.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Log.h>
#include <std_msgs/Bool.h>
#include <xmlrpcpp/XmlRpc.h>

#include <atomic>
#include <cmath>
#include <fstream>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "node_process.h"
#include "wait_for.h"

namespace diff_drive_nav
{
namespace
{
constexpr double kFloodRate = 10000.0;  // [goals/s, wall]
constexpr double kFloodSeconds = 2.0;   // [s, wall]
constexpr int kBatch = 100;             // goals back to back, then the rate is caught up
// Threads of move_base beyond those before the flood: the planning thread, and roscpp's own
// that may come and go with connections.
constexpr int kMaxExtraThreads = 4;
// Growth of move_base's peak resident memory in the second round over the first's [kB].
constexpr double kMaxRssGrowthKb = 8.0 * 1024.0;
// Bound of the wait for move_base's status list after a round [s wall].
constexpr double kStatusTimeout = 10.0;
// actionlib's status_list_timeout (5 s): a goal's status stays listed this long after it ended;
// waited between the rounds on the ROS clock, as actionlib counts it: a fixed time of
// actionlib's, not a wait for a result [s of ROS time].
constexpr double kStatusListSeconds = 6.0;
constexpr double kReachTimeout = 120.0;      // [s wall] flood over -> the last goal reached
constexpr double kWarningTimeout = 10.0;     // [s wall]
constexpr double kPositionTolerance = 0.04;  // 2 x the controller's xy_tolerance [m]
constexpr double kHeadingTolerance = 0.06;   // 2 x its yaw_tolerance [rad]
constexpr double kRestSpeed = 0.005;         // [m/s], and [rad/s] x 2

struct Point
{
  double x, y, yaw;
};
const Point kFloodPoints[2] = {{3.0, 1.2, 0.0}, {1.5, 2.0, 1.5708}};

/// Threads and VmRSS [kB] of a process from /proc.
void processStatus(int pid, int& threads, long& rss_kb)
{
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  threads = 0;
  rss_kb = 0;
  while (std::getline(status, line))
  {
    std::istringstream fields(line);
    std::string key;
    fields >> key;
    if (key == "Threads:")
      fields >> threads;
    else if (key == "VmRSS:")
      fields >> rss_kb;
  }
}

geometry_msgs::PoseStamped pose(const Point& p)
{
  geometry_msgs::PoseStamped goal;
  goal.header.frame_id = "map";
  goal.header.stamp = ros::Time::now();
  goal.pose.position.x = p.x;
  goal.pose.position.y = p.y;
  goal.pose.orientation.z = std::sin(p.yaw / 2.0);
  goal.pose.orientation.w = std::cos(p.yaw / 2.0);
  return goal;
}

class GoalFlood : public testing::Test
{
protected:
  void SetUp() override
  {
    truth_sub_ = nh_.subscribe<nav_msgs::Odometry>("/simulator/ground_truth", 10,
                                                   [this](const nav_msgs::Odometry::ConstPtr& m)
                                                   {
                                                     std::lock_guard<std::mutex> lock(mutex_);
                                                     truth_ = *m;
                                                     have_truth_ = true;
                                                   });
    collision_sub_ = nh_.subscribe<std_msgs::Bool>("/simulator/collision", 10,
                                                   [this](const std_msgs::Bool::ConstPtr& m)
                                                   {
                                                     std::lock_guard<std::mutex> lock(mutex_);
                                                     if (m->data && !colliding_)
                                                       ++collisions_;
                                                     colliding_ = m->data;
                                                   });
    rosout_sub_ = nh_.subscribe<rosgraph_msgs::Log>(
        "/rosout", 1000,
        [this](const rosgraph_msgs::Log::ConstPtr& log)
        {
          std::lock_guard<std::mutex> lock(mutex_);
          if (log->name == "/move_base" && log->msg.find("goal flood") != std::string::npos)
            warnings_.push_back(log->msg);
        });
    spinner_.start();
    actionlib::SimpleActionClient<move_base_msgs::MoveBaseAction> client("move_base", false);
    ASSERT_TRUE(client.waitForServer(ros::Duration(60.0))) << "no move_base server";
    ASSERT_TRUE(pollUntil(
        mutex_, [this] { return have_truth_; }, 60.0))
        << "no ground truth";
    pid_ = nodePid("/move_base");
    ASSERT_GT(pid_, 0) << "no pid of /move_base";
  }

  /// The robot at rest, and at goal when one is given (called with mutex_ held).
  bool atRest(const Point* goal = nullptr)
  {
    const bool still = std::abs(truth_.twist.twist.linear.x) < kRestSpeed &&
                       std::abs(truth_.twist.twist.angular.z) < 2.0 * kRestSpeed;
    if (!still || goal == nullptr)
      return still;
    const auto& p = truth_.pose.pose;
    const double yaw = 2.0 * std::atan2(p.orientation.z, p.orientation.w);
    const double heading = std::remainder(yaw - goal->yaw, 2.0 * M_PI);
    return std::hypot(p.position.x - goal->x, p.position.y - goal->y) <= kPositionTolerance &&
           std::abs(heading) <= kHeadingTolerance;
  }

  /// The number of goal statuses move_base's action server lists in its first /move_base/status
  /// stamped at or after `since` (latched, published at 5 Hz on ROS time), or -1 after
  /// kStatusTimeout. Subscribed only for this: a list of 10^4 statuses is a large message.
  long heldStatuses(const ros::Time& since)
  {
    long held = -1;
    ros::Subscriber status_sub = nh_.subscribe<actionlib_msgs::GoalStatusArray>(
        "/move_base/status", 1,
        [&](const actionlib_msgs::GoalStatusArray::ConstPtr& status)
        {
          std::lock_guard<std::mutex> lock(mutex_);
          if (status->header.stamp >= since)
            held = static_cast<long>(status->status_list.size());
        });
    pollUntil(
        mutex_, [&] { return held >= 0; }, kStatusTimeout);
    status_sub.shutdown();
    std::lock_guard<std::mutex> lock(mutex_);
    return held;
  }

  /// Floods through publish(point, index), then final; checks what the file's header says.
  template <typename Publish>
  void flood(const std::string& topic, const ros::Publisher& publisher, Publish publish,
             const Point& final_goal)
  {
    ASSERT_TRUE(pollUntil(
        mutex_, [&] { return publisher.getNumSubscribers() > 0; }, 10.0));
    {
      std::lock_guard<std::mutex> lock(mutex_);
      warnings_.clear();
    }
    int threads_before = 0;
    long rss_before = 0;
    processStatus(pid_, threads_before, rss_before);
    std::atomic<int> peak_threads{threads_before};
    std::atomic<long> peak_rss{rss_before};
    std::atomic<bool> done{false};
    std::thread sampler(
        [&]
        {
          while (!done)
          {
            int threads = 0;
            long rss = 0;
            processStatus(pid_, threads, rss);
            peak_threads = std::max(peak_threads.load(), threads);
            peak_rss = std::max(peak_rss.load(), rss);
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
          }
        });
    // Two rounds of goals paced at the rate (slower if this machine cannot keep it: logged).
    // What a flood needs (queues, the action server's status list of the last 5 s) is taken in
    // the first; a leak per goal would grow as much again in the second.
    const long goals = static_cast<long>(kFloodRate * kFloodSeconds);
    long sent = 0;
    long peak_after_first = 0;
    long held[2] = {-1, -1};  // statuses listed at the end of each round
    for (int round = 0; round < 2; ++round)
    {
      const ros::WallTime begin = ros::WallTime::now();
      const ros::Time ros_begin = ros::Time::now();
      const long before = sent;
      while (sent - before < goals)
      {
        for (int i = 0; i < kBatch; ++i, ++sent)
          publish(kFloodPoints[sent % 2], sent);
        const double ahead = (sent - before) / kFloodRate - (ros::WallTime::now() - begin).toSec();
        if (ahead > 0.0)
          ros::WallDuration(ahead).sleep();
      }
      const double elapsed = (ros::WallTime::now() - begin).toSec();
      const ros::Time round_end = ros::Time::now();
      held[round] = heldStatuses(round_end);
      ROS_INFO(
          "goal_flood: %ld goals on %s in %.2f s (%.0f/s), %.2f s of ROS time; move_base "
          "lists %ld statuses after it, peak RSS %ld kB",
          sent - before, topic.c_str(), elapsed, (sent - before) / elapsed,
          (round_end - ros_begin).toSec(), held[round], peak_rss.load());
      EXPECT_GE(held[round], 0) << "no /move_base/status after round " << round + 1;
      if (round == 0)
      {
        // On the simulated clock (the status list keeps goals for 5 s of ROS time): on a loaded
        // machine the lockstep clock runs slower than the wall clock.
        const ros::Time first_round_end = round_end;
        const bool pruned = waitUntil(
            [&] { return ros::Time::now() >= first_round_end + ros::Duration(kStatusListSeconds); },
            kReachTimeout);
        EXPECT_TRUE(pruned) << "the clock did not run " << kStatusListSeconds << " s in "
                            << kReachTimeout << " s of wall time";
        peak_after_first = peak_rss.load();
      }
    }
    publish(final_goal, sent++);
    // The flood starves the 2 cores: the control nodes may see their pose go stale and stop the
    // robot, and the last goal be aborted for it. The robot must come to rest (safe), and the
    // goal sent once more then be reached.
    const bool rested = pollUntil(
        mutex_, [&] { return atRest(); }, kReachTimeout);
    publish(final_goal, sent++);
    const bool reached = pollUntil(
        mutex_, [&] { return atRest(&final_goal); }, kReachTimeout);
    done = true;
    sampler.join();
    ROS_INFO("goal_flood: move_base threads %d -> peak %d, RSS %ld kB -> peak %ld kB",
             threads_before, peak_threads.load(), rss_before, peak_rss.load());
    EXPECT_TRUE(rested) << "the robot did not come to rest after the flood on " << topic;
    EXPECT_TRUE(reached) << "the last goal was not reached after the flood on " << topic;
    EXPECT_LE(peak_threads - threads_before, kMaxExtraThreads)
        << "move_base ran " << peak_threads - threads_before << " more threads in the flood";
    // The memory of the statuses the second round held beyond the first's, at the first round's
    // memory per status held (everything its flood took, divided by its statuses).
    const double kb_per_status =
        held[0] > 0 ? static_cast<double>(peak_after_first - rss_before) / held[0] : 0.0;
    const double more_statuses_kb = std::max(0L, held[1] - held[0]) * kb_per_status;
    ROS_INFO("goal_flood: %.3f kB per status held in the first round; the second held %ld more",
             kb_per_status, held[1] - held[0]);
    EXPECT_LT(peak_rss - peak_after_first - more_statuses_kb, kMaxRssGrowthKb)
        << "move_base grew by " << (peak_rss - peak_after_first) << " kB in the second round ("
        << (peak_after_first - rss_before) << " kB in the first, " << held[0] << " then " << held[1]
        << " statuses held: " << more_statuses_kb << " kB for the extra ones)";
    EXPECT_TRUE(pollUntil(
        mutex_,
        [&]
        {
          for (const std::string& warning : warnings_)
            if (warning.find(topic) != std::string::npos)
              return true;
          return false;
        },
        kWarningTimeout))
        << "no 'goal flood' warning naming " << topic << " from move_base";
    std::lock_guard<std::mutex> lock(mutex_);
    EXPECT_EQ(collisions_, 0) << "the simulator reported a collision";
  }

  ros::NodeHandle nh_;
  ros::AsyncSpinner spinner_{2};
  std::mutex mutex_;
  ros::Subscriber truth_sub_, collision_sub_, rosout_sub_;
  nav_msgs::Odometry truth_;
  bool have_truth_ = false;
  bool colliding_ = false;
  int collisions_ = 0;
  std::vector<std::string> warnings_;
  int pid_ = -1;
};

TEST_F(GoalFlood, SimpleGoalsAtTenThousandPerSecond)
{
  ros::Publisher publisher =
      nh_.advertise<geometry_msgs::PoseStamped>("/move_base_simple/goal", 1000);
  flood(
      "/move_base_simple/goal", publisher,
      [&](const Point& p, long /*index*/) { publisher.publish(pose(p)); }, Point{3.0, 6.5, 1.5708});
}

TEST_F(GoalFlood, ActionGoalsAtTenThousandPerSecond)
{
  ros::Publisher publisher =
      nh_.advertise<move_base_msgs::MoveBaseActionGoal>("/move_base/goal", 1000);
  flood(
      "/move_base/goal", publisher,
      [&](const Point& p, long index)
      {
        move_base_msgs::MoveBaseActionGoal goal;
        goal.header.stamp = ros::Time::now();
        goal.goal_id.stamp = goal.header.stamp;
        goal.goal_id.id = "goal_flood-" + std::to_string(index);
        goal.goal.target_pose = pose(p);
        publisher.publish(goal);
      },
      Point{1.0, 1.0, 0.0});
}

}  // namespace
}  // namespace diff_drive_nav

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_goal_flood");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
