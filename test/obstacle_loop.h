/// \file
/// The obstacle stop's whole loop without ROS, shared by its unit tests and its benchmark: the
/// simulated robot (ideal actuation) with its laser and unplanned obstacles, the obstacle guard
/// and the tracking controller, wired as the controller node wires them.
#pragma once

#include <algorithm>
#include <memory>
#include <utility>
#include <vector>

#include "diff_drive_nav/core/diff_drive_simulation.h"
#include "diff_drive_nav/core/kinematics.h"
#include "diff_drive_nav/core/laser_scanner.h"
#include "diff_drive_nav/core/motion_controller.h"
#include "diff_drive_nav/core/obstacle_guard.h"

namespace diff_drive_nav
{
class ObstacleLoop
{
public:
  static constexpr double kControlPeriod = 0.02;  ///< 50 Hz, as the controller node [s]
  static constexpr int kPhysicsPerControl = 8;    ///< 400 Hz physics, as the simulator
  static constexpr int kControlPerScan = 5;       ///< 10 Hz scans, as config/simulator.yaml

  explicit ObstacleLoop(std::shared_ptr<const ReferenceTrajectory> trajectory,
                        const ObstacleGuardParams& guard = ObstacleGuardParams())
      : controller_(ControllerParams()),
        guard_(guard, controller_.params().limits.acceleration.max_linear),
        simulation_(SimulationParams(), trajectory->at(0.0).pose),
        scanner_(LaserScanParams(), 3),
        trajectory_(std::move(trajectory))
  {
    controller_.setTrajectory(trajectory_, 0.0,
                              trajectory_->at(trajectory_->duration()).pose.theta);
  }

  DiffDriveSimulation& simulation() { return simulation_; }
  const ObstacleGuard& guard() const { return guard_; }
  const ControllerOutput& output() const { return output_; }
  double time() const { return time_; }
  /// The speed cap of the last cycle [m/s] (+inf: none).
  double cap() const { return cap_; }
  /// The trajectory's own speed at the controller's clock [m/s].
  double plannedSpeed() const
  {
    return std::abs(trajectory_->at(std::max(0.0, controller_.trajectoryClock())).v);
  }
  /// Largest drop of the reference speed per second while tracking [m/s^2].
  double maxReferenceDeceleration() const { return max_reference_deceleration_; }

  /// One control period; returns the phase.
  ControlPhase step()
  {
    if (cycle_++ % kControlPerScan == 0)
    {
      // The points are placed with the pose the scan was taken from (the node uses tf at the
      // scan's stamp).
      const Pose2D laser_pose = composePoses(simulation_.pose(), kLaserMount);
      const LaserScanParams& laser = scanner_.params();
      points_ = scanPoints(laser_pose, laser.angleMin(), laser.angleIncrement(),
                           scanner_.scan(laser_pose, nullptr, 65, simulation_.obstacles()),
                           laser.range_min, laser.range_max);
    }
    if (const ReferenceTrajectory* tracked = controller_.trackedTrajectory())
    {
      const ObstacleGuardParams& p = guard_.params();
      const double radius = SimulationParams().robot.robot_radius;
      const double free = freePathLength(*tracked, controller_.trajectoryClock(),
                                         p.horizon(controller_.params().limits.max_linear_speed),
                                         radius + p.corridor_margin, points_, p.sample_time);
      cap_ = guard_.update(free, time_);
      controller_.setReferenceSpeedCap(cap_, p.deceleration);
    }
    output_ = controller_.update(simulation_.pose(), time_);
    if (output_.phase == ControlPhase::kTracking)
    {
      max_reference_deceleration_ =
          std::max(max_reference_deceleration_,
                   (last_reference_speed_ - output_.reference.v) / kControlPeriod);
      last_reference_speed_ = output_.reference.v;
    }
    for (int i = 0; i < kPhysicsPerControl; ++i)
      simulation_.stepTwist(output_.command, kControlPeriod / kPhysicsPerControl);
    time_ += kControlPeriod;
    return output_.phase;
  }

  /// Steps until condition(phase) holds or the time limit [s] passes; true when it held.
  template <typename Condition>
  bool runUntil(Condition condition, double time_limit)
  {
    while (time_ < time_limit)
    {
      if (condition(step()))
        return true;
    }
    return false;
  }

private:
  /// laser_link in base_link (config/simulator.yaml, the URDF).
  static constexpr Pose2D kLaserMount{0.1, 0.0, 0.0};

  MotionController controller_;
  ObstacleGuard guard_;
  DiffDriveSimulation simulation_;
  LaserScanner scanner_;
  std::shared_ptr<const ReferenceTrajectory> trajectory_;
  ControllerOutput output_;
  std::vector<Point2D> points_;
  double cap_ = 0.0;
  double time_ = 0.0;
  int cycle_ = 0;
  double last_reference_speed_ = 0.0;
  double max_reference_deceleration_ = 0.0;
};

}  // namespace diff_drive_nav
