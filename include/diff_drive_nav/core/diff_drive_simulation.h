/// \file
/// The simulated robot, ROS-free: two DC motors, their encoders, the unicycle, and the robot
/// disc against an occupancy grid. The simulator node and the benchmarks step it.
#pragma once

#include <cstdint>
#include <random>

#include "diff_drive_nav/core/dc_motor.h"
#include "diff_drive_nav/core/obstacles.h"
#include "diff_drive_nav/core/occupancy_grid.h"
#include "diff_drive_nav/core/robot_params.h"
#include "diff_drive_nav/core/types.h"
#include "diff_drive_nav/core/wheel_encoder.h"

namespace diff_drive_nav
{
/// Everything the simulated robot is made of.
struct SimulationParams
{
  RobotParams robot;                    ///< Geometry and robot radius (config/robot.yaml)
  DcMotorParams motor;                  ///< Both wheel motors
  EncoderParams encoder;                ///< Both wheel encoders
  double velocity_noise = 0.0;          ///< Std. dev. of the reported wheel speeds [rad/s], >= 0
  unsigned seed = 1;                    ///< Seed of the noise generator (runs are repeatable)
  std::int8_t occupied_threshold = 65;  ///< Map cells >= this are walls (1..100)

  /// Throws std::invalid_argument naming the first parameter that breaks its rule.
  void validate() const;
};

/// The world the simulator makes of a map: free space only where the map knows it is free. Its
/// unknown cells (any value < 0) and a ring of cells around it become walls (kOccupiedCell);
/// known cells keep their value. A map's unknown cells are ground no laser saw into: the outside
/// of a building, or walls drawn in grey (map_server's trinary mode reads grey as unknown). The
/// simulated laser must see them and the robot hit them, and no robot may drive off the map's
/// edge into ground without walls. The ring moves the origin one cell out (the map's cells keep
/// their place in the map frame); an empty map stays empty.
OccupancyGrid closedWorld(const OccupancyGrid& map);

/// The true state of the simulated robot and what its encoders report.
class DiffDriveSimulation
{
public:
  DiffDriveSimulation(const SimulationParams& params, const Pose2D& initial_pose);

  /// Sets the world from a map: collisions are checked against closedWorld(map) (no walls
  /// until the first call).
  void setMap(const OccupancyGrid& map);
  bool hasMap() const { return has_map_; }
  /// closedWorld of the map set by setMap (an empty grid before): what the laser sees.
  const OccupancyGrid& map() const { return map_; }

  /// The unplanned obstacles: collisions are checked against them as against the walls.
  ObstacleSet& obstacles() { return obstacles_; }
  const ObstacleSet& obstacles() const { return obstacles_; }

  /// One physics step with both motor voltages held for dt: exact motor response, the wheel
  /// angle increments make the step's arc.
  /// \param voltages  Motor commands [V] (clamped to the supply)
  /// \param dt        Step length [s], > 0
  void stepMotors(const WheelVoltages& voltages, double dt);

  /// One step of ideal actuation: the body follows the twist exactly, the wheels with it.
  /// \param twist  Body twist (v [m/s], omega [rad/s])
  /// \param dt     Step length [s], > 0
  void stepTwist(const Twist2D& twist, double dt);

  /// True pose in the map frame.
  const Pose2D& pose() const { return pose_; }
  /// True body twist of the last step (zero translation while pushed against a wall).
  const Twist2D& twist() const { return twist_; }
  /// True wheel speeds (right, left) [rad/s].
  const WheelSpeeds& wheelSpeeds() const { return wheel_speeds_; }
  /// Encoder angles (right, left) [rad]: quantised, with the encoder error.
  WheelAngles encoderPositions() const;
  /// Reported wheel speeds: the true speeds plus the velocity noise [rad/s].
  WheelSpeeds measuredWheelSpeeds();

  /// True while the robot disc touches a wall (its translation is blocked).
  bool inCollision() const { return in_collision_; }
  /// Number of contacts so far (each start of a collision counts once).
  int contacts() const { return contacts_; }
  /// True when the disc at this pose overlaps a wall of the map or an unplanned obstacle.
  bool collides(const Pose2D& pose) const;

private:
  /// Moves the body by one arc (increment of distance [m] and heading [rad]) unless that puts
  /// the disc into a wall; then only the heading changes (a disc turning in place never hits).
  void move(const Twist2D& arc, double dt);

  SimulationParams params_;
  OccupancyGrid map_;
  bool has_map_ = false;
  ObstacleSet obstacles_;
  Pose2D pose_;
  Twist2D twist_;
  WheelSpeeds wheel_speeds_;
  WheelEncoder right_encoder_;
  WheelEncoder left_encoder_;
  std::mt19937 random_;
  std::normal_distribution<double> gaussian_{0.0, 1.0};
  bool in_collision_ = false;
  int contacts_ = 0;
};

}  // namespace diff_drive_nav
