#include "diff_drive_nav/ros/controller_reconfigure.h"

#include <stdexcept>

#include "diff_drive_nav/ros/logging.h"

namespace diff_drive_nav
{
namespace
{
constexpr char kLogName[] = "controller";
}  // namespace

ControllerParams withConfig(const ControllerParams& params, const ControllerConfig& config)
{
  ControllerParams p = params;
  p.point_to_point.k_rho = config.k_rho;
  p.point_to_point.k_alpha = config.k_alpha;
  p.point_to_point.k_beta = config.k_beta;
  p.lyapunov.k_v = config.k_v;
  p.lyapunov.k_omega = config.k_omega;
  p.tracking.k1 = config.k1;
  p.tracking.k3 = config.k3;
  p.tracking.k4 = config.k4;
  p.xy_tolerance = config.xy_tolerance;
  p.yaw_tolerance = config.yaw_tolerance;
  p.limits.max_linear_speed = config.max_linear_speed;
  p.limits.max_angular_speed = config.max_angular_speed;
  return p;
}

ControllerConfig toConfig(const ControllerParams& params, ControllerConfig config)
{
  config.k_rho = params.point_to_point.k_rho;
  config.k_alpha = params.point_to_point.k_alpha;
  config.k_beta = params.point_to_point.k_beta;
  config.k_v = params.lyapunov.k_v;
  config.k_omega = params.lyapunov.k_omega;
  config.k1 = params.tracking.k1;
  config.k3 = params.tracking.k3;
  config.k4 = params.tracking.k4;
  config.xy_tolerance = params.xy_tolerance;
  config.yaw_tolerance = params.yaw_tolerance;
  config.max_linear_speed = params.limits.max_linear_speed;
  config.max_angular_speed = params.limits.max_angular_speed;
  return config;
}

ControllerReconfigure::ControllerReconfigure(const ros::NodeHandle& private_nh,
                                             MotionController& controller)
    : controller_(controller)
{
  server_ = std::make_unique<dynamic_reconfigure::Server<ControllerConfig>>(mutex_, private_nh);
  // The server starts from what the node runs with (robot.yaml's speed limits are shared names
  // that the server would not see), not from the .cfg defaults.
  server_->updateConfig(toConfig(controller_.params(), ControllerConfig::__getDefault__()));
  server_->setCallback([this](ControllerConfig& config, uint32_t level)
                       { onReconfigure(config, level); });
}

void ControllerReconfigure::onReconfigure(ControllerConfig& config, uint32_t)
{
  const ControllerParams candidate = withConfig(controller_.params(), config);
  try
  {
    controller_.setParams(candidate);
    ROS_INFO_NAMED(kLogName,
                   "%s: reconfigured: k_rho=%g k_alpha=%g k_beta=%g k_v=%g k_omega=%g k1=%g "
                   "k3=%g k4=%g xy_tolerance=%g m yaw_tolerance=%g rad max_linear_speed=%g m/s "
                   "max_angular_speed=%g rad/s",
                   nodeName(), config.k_rho, config.k_alpha, config.k_beta, config.k_v,
                   config.k_omega, config.k1, config.k3, config.k4, config.xy_tolerance,
                   config.yaw_tolerance, config.max_linear_speed, config.max_angular_speed);
  }
  catch (const std::invalid_argument& error)
  {
    ROS_ERROR_NAMED(kLogName, "%s: reconfigure refused: %s; the old values are kept", nodeName(),
                    error.what());
    config = toConfig(controller_.params(), config);  // reported back as the current values
  }
}

}  // namespace diff_drive_nav
