#include "diff_drive_nav/core/obstacle_scene.h"

#include <algorithm>
#include <utility>

#include "diff_drive_nav/core/obstacle_layer.h"

namespace diff_drive_nav
{
ObstacleScene::ObstacleScene(const ObstacleGuardParams& params, double robot_radius)
    : params_(params), robot_radius_(robot_radius)
{
}

void ObstacleScene::setMap(OccupancyGrid map)
{
  map_ = std::make_unique<OccupancyGrid>(std::move(map));
  layer_.reset();
}

std::size_t ObstacleScene::addScan(const LaserScanData& scan)
{
  std::size_t cleared = 0;
  if (layer_ && map_)
    cleared = clearSeenThrough(*layer_, *map_, scan.laser, scan.angle_min, scan.angle_increment,
                               scan.ranges, scan.range_min, scan.range_max, params_.map_tolerance);
  scan_points_ = diff_drive_nav::scanPoints(scan.laser, scan.angle_min, scan.angle_increment,
                                            scan.ranges, scan.range_min, scan.range_max);
  unexplained_points_ = diff_drive_nav::unexplainedPoints(
      scan_points_, map_.get(), params_.occupied_threshold, params_.map_tolerance);
  return cleared;
}

double ObstacleScene::freeLength(const ReferenceTrajectory& trajectory, double clock,
                                 double max_speed) const
{
  const double horizon = params_.horizon(max_speed);
  return std::min(
      freePathLength(trajectory, clock, horizon, robot_radius_ + params_.corridor_margin,
                     unexplained_points_, params_.sample_time),
      freePathLength(trajectory, clock, horizon, robot_radius_, scan_points_, params_.sample_time));
}

bool ObstacleScene::markUnexplained()
{
  if (!map_)
    return false;
  if (!layer_)
    layer_ = std::make_unique<OccupancyGrid>(*map_);
  markPoints(unexplained_points_, *layer_);
  return true;
}

std::size_t ObstacleScene::clearLayer()
{
  if (!map_)
    return 0;
  const std::size_t marked = layer_ ? markedCells(*layer_, *map_) : 0;
  layer_ = std::make_unique<OccupancyGrid>(*map_);
  return marked;
}

}  // namespace diff_drive_nav
