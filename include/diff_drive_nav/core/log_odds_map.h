/// \file
/// An occupancy grid built from laser scans: log-odds per cell, hits at the returns, misses
/// along the rays (the supercover walk), unknown where no ray has been; the grid grows to take
/// in what the laser sees. ROS-free.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <vector>

#include "diff_drive_nav/core/occupancy_grid.h"
#include "diff_drive_nav/core/scan_matcher.h"
#include "diff_drive_nav/core/types.h"

namespace diff_drive_nav
{
/// The map builder's parameters (config/localizer.yaml).
struct LogOddsMapParams
{
  double resolution = 0.05;  ///< Cell edge [m], > 0
  /// Initial extent: a square of this side centred on the first scan's origin [m], > 0; the
  /// grid grows (by at least grow_margin) when a ray leaves it.
  double initial_size = 10.0;
  double grow_margin = 2.0;  ///< [m], > 0
  double max_size = 200.0;   ///< The grid never grows beyond this side [m], >= initial_size
  /// Log-odds added per return in a cell (> 0) and per ray through it (< 0). A miss outweighs a
  /// hit, so that the free cell in front of a wall, which noisy returns hit about half of the
  /// time, ends free rather than thickening the wall.
  double hit_log_odds = 0.9;
  double miss_log_odds = -1.2;
  double min_log_odds = -4.0;  ///< Clamps, so that a cell can change its mind (< 0)
  double max_log_odds = 4.0;   ///< (> 0)
  /// Published cells: occupied above this log-odds (> 0), free below its negative, unknown
  /// between (and where no ray has been).
  double occupied_log_odds = 0.5;

  /// Throws std::invalid_argument naming the first parameter that breaks its rule.
  void validate() const;
};

/// The far sides of walls seen from one side, closed: grid, and occupied too the cells not
/// seen that lie straight behind a wall cell (>= occupied_threshold; up to depth cells, in the
/// 4 axis directions, up to the first seen cell) whose other side is a seen open cell (see
/// LogOddsMap::toMatchingGrid for why).
/// \param seen  Row-major, as grid's cells: a ray has reached the cell
/// \throws std::invalid_argument when depth < 1, occupied_threshold is not in [1, 100] or seen
///         does not have the grid's size
OccupancyGrid closeFarSidesOfWalls(const OccupancyGrid& grid, const std::vector<bool>& seen,
                                   std::int8_t occupied_threshold, int depth);

/// The same for a map without the rays (a known map, a saved one): its known cells are the seen
/// ones. A saved map's walls are its seen faces, with unknown space behind.
OccupancyGrid closeFarSidesOfWalls(const OccupancyGrid& map, std::int8_t occupied_threshold,
                                   int depth);

class LogOddsMap
{
public:
  /// \throws std::invalid_argument when params.validate() does
  explicit LogOddsMap(const LogOddsMapParams& params);

  const LogOddsMapParams& params() const { return params_; }
  bool empty() const { return width_ == 0; }

  /// Adds one scan seen with the robot at pose (map frame): misses on every cell the ray from
  /// the laser to a return (or to a no-return beam end) touches, except the return's own cell,
  /// then a hit there. Points that are not finite are skipped.
  /// \return false (map unchanged) when the pose is not finite
  bool insert(const ScanPoints& scan, const Pose2D& pose);

  /// The grid as nav_msgs/OccupancyGrid values: 100 occupied, 0 free, -1 unknown.
  OccupancyGrid toOccupancyGrid() const;

  /// Log-odds of the cell holding a map-frame point (0 off the grid).
  double logOdds(double x, double y) const;

  /// The grid to match scans against (the localizer's distance field): toOccupancyGrid(), and
  /// occupied too the cells no ray has reached that lie behind an occupied cell (up to depth
  /// cells straight behind it, 4-neighbour) whose other side a ray has reached without making
  /// it occupied: the far side of a wall seen from one side only. As unknown it would end the
  /// wall, to the field, where its seen cells end, and the returns on its real far face, seen
  /// later from the other side, would pull the pose by the missing thickness. Closed only one
  /// cell deep, a wall with unknown space behind it was two cells thick to the field, which is
  /// flat between their centres: returns pushed half a cell into it by a pose error felt no
  /// pull back, and a localizer one cell off stayed there. Unseen cells in front of a far wall,
  /// between its diverging rays, stay unknown (closed, they would move its face towards the
  /// robot).
  /// \param depth  Cells closed behind a wall cell, >= 1
  /// \throws std::invalid_argument when depth < 1
  OccupancyGrid toMatchingGrid(int depth = 1) const;

  /// Number of scans inserted.
  int scans() const { return scans_; }

private:
  /// Makes the grid cover the box [min, max] (map frame), within max_size.
  void cover(const Eigen::Vector2d& min, const Eigen::Vector2d& max);
  void update(int col, int row, double delta);

  LogOddsMapParams params_;
  int width_ = 0, height_ = 0;
  Eigen::Vector2d origin_{0.0, 0.0};  ///< Lower-left corner of cell (0, 0) [m]
  std::vector<float> log_odds_;
  std::vector<bool> seen_;  ///< A ray has reached the cell (as log_odds_)
  int scans_ = 0;
};

}  // namespace diff_drive_nav
