/// \file
/// Live tuning of the controller through dynamic_reconfigure (cfg/Controller.cfg): the gains of
/// the three laws, the goal tolerances and the speed limits. A change is validated as at
/// start-up (ControllerParams::validate); an invalid one (an unstable gain, a zero tolerance) is
/// refused with the reason in the log and the old values stay, in the controller and in what
/// the server reports back.
#pragma once

#include <dynamic_reconfigure/server.h>
#include <ros/ros.h>

#include <memory>

#include "diff_drive_nav/ControllerConfig.h"
#include "diff_drive_nav/core/motion_controller.h"

namespace diff_drive_nav
{
/// The reconfigurable fields of params replaced by config's.
ControllerParams withConfig(const ControllerParams& params, const ControllerConfig& config);
/// config with the reconfigurable fields of params.
ControllerConfig toConfig(const ControllerParams& params, ControllerConfig config);

class ControllerReconfigure
{
public:
  /// Starts the server on private_nh (~set_parameters), from the controller's current values.
  ControllerReconfigure(const ros::NodeHandle& private_nh, MotionController& controller);

private:
  void onReconfigure(ControllerConfig& config, uint32_t level);

  MotionController& controller_;
  boost::recursive_mutex mutex_;
  std::unique_ptr<dynamic_reconfigure::Server<ControllerConfig>> server_;
};

}  // namespace diff_drive_nav
