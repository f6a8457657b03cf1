/// \file
/// Configuration-space obstacles (SPEC §2 step 0): every obstacle, and the map border, grown by
/// the robot's radius with an exact Euclidean distance transform, so the grown zone is a disc of
/// that radius around each obstacle cell, not a square.
#pragma once

#include <vector>

#include "diff_drive_nav/core/occupancy_grid.h"

namespace diff_drive_nav
{
/// Cell value of the inflated grid for a cell within the robot's radius of an obstacle (but not
/// an obstacle itself): the robot's centre may not go there, though it may leave it.
constexpr std::int8_t kInflatedCell = 99;

/// Squared Euclidean distance transform (Felzenszwalb and Huttenlocher 2012, exact, linear time).
/// \param is_seed  Row-major flags, width * height of them; true marks a seed (obstacle) cell
/// \param width, height  Grid size [cells]
/// \return For each cell the squared distance between its centre and the nearest seed's centre
///         [cells^2]; +infinity when there is no seed at all
std::vector<double> squaredDistanceTransform(const std::vector<bool>& is_seed, int width,
                                             int height);

/// What counts as an obstacle and how far it is grown.
struct InflationParams
{
  double robot_radius = 0.20;  ///< Radius of the circle enclosing the robot [m], >= 0
  bool allow_unknown = false;  ///< Unknown cells (-1) are free when true, obstacles when false
  /// Cells with a value >= this (0..100) are obstacles, as nav_msgs/OccupancyGrid users expect
  int occupied_threshold = 65;
  /// Clearance kept on top of robot_radius, for the controller's tracking error [m], >= 0
  double safety_margin = 0.03;
  /// Grow by one cell diagonal more: the distance transform measures centre to centre, but the
  /// robot's centre may be anywhere in a free cell and an obstacle fills its whole cell. With
  /// this on, a free cell guarantees robot_radius + safety_margin between the robot's centre
  /// and every obstacle cell's area (what the simulator's collision check measures). Off: the
  /// seed's plain centre-to-centre inflation.
  bool cover_cells = true;

  /// Distance from an obstacle cell's centre within which a cell is inflated [m].
  /// \param resolution  Cell edge length of the map [m/cell]
  double inflationRadius(double resolution) const;

  /// Throws std::invalid_argument naming the parameter that breaks its rule.
  void validate() const;
};

/// True when a cell of the input map is an obstacle under these parameters.
bool isObstacleCell(std::int8_t value, const InflationParams& params);

/// The inflated grid: kOccupiedCell (100) on obstacles, kInflatedCell (99) where the distance
/// from the cell's centre to an obstacle cell's centre, or to the centre of a virtual obstacle
/// cell just outside the map border, is <= inflationRadius(), kFreeCell (0) elsewhere. The robot's
/// centre may be exactly where value == 0. Same size, resolution and origin as the map.
OccupancyGrid inflate(const OccupancyGrid& map, const InflationParams& params);

}  // namespace diff_drive_nav
