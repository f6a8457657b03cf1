/// \file
/// A /clock driven by a rostest for a node under test without the simulator (use_sim_time in
/// the .test): the clock steps on a thread of its own and, as the simulator's does
/// (core/lockstep_gate.h), waits at each tick of the node for the node's answer on its ~tick
/// topic, so that the node sees the same simulated time between its ticks however late the
/// machine runs it. What the test feeds the node on the simulated clock (e.g. a localisation
/// pose) is published by onStep() on the same thread, before the /clock it is stamped with, so
/// that a test thread starved by the machine's load cannot make it late either.
#pragma once

#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <std_msgs/Header.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <string>
#include <thread>
#include <utility>

#include "diff_drive_nav/core/lockstep_gate.h"

namespace diff_drive_nav
{
struct LockstepClockParams
{
  std::string tick_topic = "controller/tick";  ///< The node's answers (std_msgs/Header stamps)
  double tick_period = 0.02;                   ///< The node's period [s, simulated]
  double step = 0.005;                         ///< Clock step [s, simulated]
  /// The clock starts after this [s, simulated]; a clock of a later test in the same process
  /// starts where the last one stopped (time()), since nodes take a clock going back for a reset.
  double start = 1.0;
  double real_time_factor = 1.0;  ///< At most this many simulated s per wall s
  /// Wall time the clock waits for an answer before it runs on without (a node that died) [s].
  double wall_timeout = 2.0;
};

class LockstepClock
{
public:
  /// Called on the clock's thread with each new time before it is published on /clock.
  using StepCallback = std::function<void(const ros::Time&)>;

  LockstepClock(const LockstepClockParams& params, StepCallback on_step)
      : params_(params), on_step_(std::move(on_step)), gate_(gateParams(params))
  {
    nh_.setCallbackQueue(&queue_);
    clock_publisher_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", 10);
    tick_subscriber_ = nh_.subscribe<std_msgs::Header>(
        params_.tick_topic, 10,
        [this](const std_msgs::Header::ConstPtr& tick) { gate_.onCommand(tick->stamp.toSec()); },
        ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
    thread_ = std::thread([this] { run(); });
  }
  ~LockstepClock()
  {
    running_ = false;
    thread_.join();
  }
  /// The last time published [s, simulated].
  double time() const { return now_; }

  LockstepClock(const LockstepClock&) = delete;
  LockstepClock& operator=(const LockstepClock&) = delete;

private:
  static LockstepGateParams gateParams(const LockstepClockParams& params)
  {
    LockstepGateParams gate;
    gate.max_lead = params.tick_period;  // stops at each tick of the node until it is answered
    gate.wall_timeout = params.wall_timeout;
    return gate;
  }

  void run()
  {
    // Pacing, not a wait for a condition: the clock runs no faster than real_time_factor.
    const auto pace = std::chrono::duration<double>(params_.step / params_.real_time_factor);
    double now = params_.start;
    now_ = now;
    while (running_ && ros::ok())
    {
      queue_.callAvailable();
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
              .count();
      const double next = now + params_.step;
      if (gate_.allows(next, wall))
      {
        now = next;
        const ros::Time time(now);
        on_step_(time);
        rosgraph_msgs::Clock clock;
        clock.clock = time;
        clock_publisher_.publish(clock);
        now_ = now;
      }
      std::this_thread::sleep_for(pace);
    }
  }

  LockstepClockParams params_;
  StepCallback on_step_;
  LockstepGate gate_;  ///< Only touched on the clock's thread (its queue is called there)
  ros::CallbackQueue queue_;
  ros::NodeHandle nh_;
  ros::Publisher clock_publisher_;
  ros::Subscriber tick_subscriber_;
  std::atomic<double> now_{0.0};
  std::atomic<bool> running_{true};
  std::thread thread_;
};

}  // namespace diff_drive_nav
