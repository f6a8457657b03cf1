#include "diff_drive_nav/ros/cmd_mux_node.h"

#include <std_msgs/Header.h>
#include <std_msgs/String.h>

#include <boost/bind/bind.hpp>

#include "diff_drive_nav/ros/clock.h"
#include "diff_drive_nav/ros/conversions.h"
#include "diff_drive_nav/ros/logging.h"
#include "diff_drive_nav/ros/parameters.h"

namespace diff_drive_nav
{
namespace
{
constexpr char kLogName[] = "cmd_mux";

CommandMuxParams loadCommandMuxParams(const ros::NodeHandle& nh, const ros::NodeHandle& private_nh)
{
  ParameterReader reader(nh, private_nh);
  CommandMuxParams params;
  reader.read("teleop_timeout", params.teleop_timeout, "s");
  reader.read("autonomy_timeout", params.autonomy_timeout, "s");
  reader.read("rate", params.rate, "Hz");
  params.validate();
  reader.log(kLogName);
  return params;
}

/// Seconds of ROS time (simulated time under use_sim_time), the clock of the timeouts.
double nowSeconds()
{
  return ros::Time::now().toSec();
}

}  // namespace

CmdMuxNode::CmdMuxNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh)
    : params_(loadCommandMuxParams(nh, private_nh)), mux_(params_)
{
  command_publisher_ = nh.advertise<geometry_msgs::Twist>("cmd_vel", 1);
  active_source_publisher_ = private_nh.advertise<std_msgs::String>("active_source", 1, true);
  tick_publisher_ = private_nh.advertise<std_msgs::Header>("tick", 10);
  publishActiveSource();

  // The timeouts count from ros::Time::now(), 0 until the first /clock with /use_sim_time: a
  // command taken at 0 would have timed out at the first clock, and the first tick be due at 0
  // (ros/clock.h).
  waitForFirstClock(kLogName, "the first command may be taken as timed out at once");
  using boost::placeholders::_1;
  teleop_subscriber_ = nh.subscribe<geometry_msgs::Twist>(
      "teleop/cmd_vel", 1, boost::bind(&CmdMuxNode::onCommand, this, CommandSource::kTeleop, _1));
  autonomy_subscriber_ = nh.subscribe<geometry_msgs::Twist>(
      "controller/cmd_vel", 1,
      boost::bind(&CmdMuxNode::onCommand, this, CommandSource::kAutonomy, _1));
  tick_timer_ = std::make_unique<GridTimer>(
      nh, 1.0 / params_.rate, 0.0, [this](const ros::TimerEvent& event) { onTick(event); });
}

void CmdMuxNode::onCommand(CommandSource source, const geometry_msgs::Twist::ConstPtr& command)
{
  if (!isFinite(*command))
  {
    ROS_WARN_THROTTLE_NAMED(kBadInputLogPeriod, kLogName,
                            "%s: dropped a non-finite command from %s", nodeName(),
                            toString(source).c_str());
    return;
  }
  const MuxDecision decision = mux_.offer(source, nowSeconds());
  apply(decision);
  if (decision.forward)
    command_publisher_.publish(*command);
}

void CmdMuxNode::onTick(const ros::TimerEvent& event)
{
  apply(mux_.tick(nowSeconds()));
  std_msgs::Header tick;
  tick.stamp = event.current_expected;  // on the grid
  tick_publisher_.publish(tick);
}

void CmdMuxNode::apply(const MuxDecision& decision)
{
  if (decision.source_changed)
  {
    publishActiveSource();
    ROS_INFO_NAMED(kLogName, "%s: %s in charge", nodeName(), toString(mux_.activeSource()).c_str());
  }
  if (decision.send_stop)
    command_publisher_.publish(geometry_msgs::Twist());
}

void CmdMuxNode::publishActiveSource()
{
  std_msgs::String active;
  active.data = toString(mux_.activeSource());
  active_source_publisher_.publish(active);
}

}  // namespace diff_drive_nav
