/// \file
/// What the controller knows of the obstacles around it, ROS-free (the glue between the latest
/// scan, the static map and the obstacle guard): the scan's points in the map frame, those the
/// static map does not explain, how far the reference may go before either kind blocks it, and
/// the obstacle layer (/obstacle_map: the static map plus the points marked for a detour) that
/// later scans clear again where they see through it.
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include "diff_drive_nav/core/motion_controller.h"
#include "diff_drive_nav/core/obstacle_guard.h"
#include "diff_drive_nav/core/occupancy_grid.h"
#include "diff_drive_nav/core/types.h"

namespace diff_drive_nav
{
/// A laser scan as the controller receives it (sensor_msgs/LaserScan without the header).
struct LaserScanData
{
  Pose2D laser;                ///< Pose of the laser in the map frame at the scan's stamp [m, rad]
  double angle_min = 0.0;      ///< Direction of the first beam in the laser frame [rad]
  double angle_increment = 0;  ///< Between beams [rad]
  std::vector<float> ranges;   ///< [m]
  double range_min = 0.0;      ///< [m]
  double range_max = 0.0;      ///< [m]
};

class ObstacleScene
{
public:
  /// \param params        The obstacle guard's (tolerances, corridor, sampling)
  /// \param robot_radius  [m]
  ObstacleScene(const ObstacleGuardParams& params, double robot_radius);

  /// A new static map; the obstacle layer starts afresh from it at the next detour.
  void setMap(OccupancyGrid map);
  /// The static map, nullptr before the first.
  const OccupancyGrid* map() const { return map_.get(); }

  /// Takes the scan as the latest: first clears the marked cells of the layer it sees through
  /// (the obstacle's own cells stay, within map_tolerance before each return), then finds its
  /// points and those the static map does not explain.
  /// \return The number of layer cells cleared
  std::size_t addScan(const LaserScanData& scan);

  /// Path length [m] free of the latest scan's points ahead of the reference at clock `clock`
  /// [s] (+inf: none within the guard's horizon at max_speed [m/s]). Two rules
  /// (docs/obstacles.md): a point the static map does not explain blocks within the corridor
  /// robot_radius + corridor_margin; any point at all, a wall included, blocks within the bare
  /// robot_radius, since the robot would touch it there.
  double freeLength(const ReferenceTrajectory& trajectory, double clock, double max_speed) const;

  /// Marks the unexplained points of the latest scan on the obstacle layer (made from the static
  /// map first; it keeps what earlier detours marked). \return false without a static map
  bool markUnexplained();
  /// Forgets the marked obstacles: the layer becomes the static map again (without one: none).
  /// \return The number of marked cells there were
  std::size_t clearLayer();
  /// /map plus the obstacles marked so far; nullptr before the first detour after a new map.
  const OccupancyGrid* layer() const { return layer_.get(); }

  const std::vector<Point2D>& scanPoints() const { return scan_points_; }
  const std::vector<Point2D>& unexplainedPoints() const { return unexplained_points_; }

private:
  ObstacleGuardParams params_;
  double robot_radius_;
  std::unique_ptr<OccupancyGrid> map_;
  std::unique_ptr<OccupancyGrid> layer_;
  std::vector<Point2D> scan_points_;
  std::vector<Point2D> unexplained_points_;
};

}  // namespace diff_drive_nav
