/// \file
/// Configuration-space obstacles (SPEC §2 step 0): every obstacle, and the map border, grown by
/// the robot's radius with an exact Euclidean distance transform, so the grown zone is a disc of
/// that radius around each obstacle cell, not a square.
#pragma once

#include <cstdint>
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
  /// Grow by one cell diagonal more. For inflate(): the distance transform measures centre to
  /// centre, but the robot's centre may be anywhere in a free cell and an obstacle fills its
  /// whole cell; with this on, a free cell guarantees robot_radius + safety_margin between the
  /// robot's centre and every obstacle cell's area. The planner's ClearanceField is exact
  /// without it (off by default); on, it keeps the old whole-cell conservatism there too.
  bool cover_cells = false;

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

/// Cell value of the planner's configuration grid (ClearanceField::cellMap()) for a cell whose
/// centre is not admissible but whose area may hold admissible points: the trajectory
/// generator's corner check ([0, 50] free) accepts it, so it accepts every point the planner
/// admits.
constexpr std::int8_t kPartlyFreeCell = 50;

/// Exact clearance on an occupancy grid (SPEC §2 step 0, "grow the obstacles"): the Euclidean
/// distance from a point to the nearest obstacle cell's square (obstacle: isObstacleCell(); the
/// area outside the map counts as obstacle). A point is admissible exactly when the disc of
/// radius robot_radius + safety_margin (+ a cell diagonal with cover_cells) around it touches no
/// obstacle square: clearance > requiredClearance(). Coordinates are grid coordinates [cells]
/// (OccupancyGrid::worldToGrid).
///
/// The exact distance from each cell's centre to the nearest obstacle square is one separable
/// distance transform (three lower envelopes of parabolas per line, linear time); a point's
/// clearance is bounded by it within half a cell diagonal (the distance is 1-Lipschitz), and
/// computed exactly from the obstacle squares around it wherever that bound cannot decide.
class ClearanceField
{
public:
  ClearanceField() = default;
  /// \throws std::invalid_argument when the inflation parameters are invalid
  ClearanceField(const OccupancyGrid& map, const InflationParams& params);

  int width() const { return width_; }
  int height() const { return height_; }
  /// robot_radius + safety_margin (+ cell diagonal with cover_cells) [cells]
  double requiredClearance() const { return required_; }

  /// Distance from (x, y) [cells] to the nearest obstacle square [cells]: exact whenever it is
  /// below requiredClearance() + kExactBand, otherwise a lower bound of at least that. 0 in an
  /// obstacle or off the map.
  double clearance(double x, double y) const;

  /// Exact distance from the centre of cell (col, row) to the nearest obstacle square [cells].
  double centreClearance(int col, int row) const
  {
    return centre_clearance_[static_cast<std::size_t>(row) * width_ + col];
  }

  /// True when the disc of requiredClearance() around the point clears every obstacle square
  /// by more than kSlack (a point exactly tangent does not count).
  bool isAdmissible(double x, double y) const { return clearance(x, y) > required_ + kSlack; }

  /// True when every point of the segment is admissible; sphere tracing: from each point the
  /// disc of its clearance minus requiredClearance() is admissible, so the next point checked is
  /// that far along. Refuses a segment whose clearance dips below requiredClearance() + kSlack
  /// (never loses more than kSlack against the exact geometry).
  bool isSegmentAdmissible(double x0, double y0, double x1, double y1) const;

  /// The planner's configuration grid: kOccupiedCell on obstacles, kFreeCell where the cell's
  /// centre is admissible, kPartlyFreeCell where the centre is not but some point of the cell
  /// may be, kInflatedCell where no point of the cell is admissible. Same geometry as the map.
  const OccupancyGrid& cellMap() const { return cell_map_; }

  /// Clearance below which clearance() is exact (above requiredClearance()) [cells].
  static constexpr double kExactBand = 1.5;
  /// Margin of every admissibility decision [cells] (sphere tracing needs a positive step).
  static constexpr double kSlack = 1e-6;

  /// True on an obstacle cell of the map (isObstacleCell()) and off the map: what every
  /// clearance is measured to (a map update compares these flags to find its changed cells).
  bool isObstacle(int col, int row) const;

private:
  int width_ = 0;
  int height_ = 0;
  double required_ = 0.0;
  std::vector<double> centre_clearance_;  ///< Row-major, [cells]
  std::vector<std::uint8_t> obstacle_;    ///< Row-major flags of the map's obstacle cells
  /// Per row, width_ + 1 entries: [c] is the first obstacle column >= c of the row (width_ when
  /// none). The exact checks visit only the obstacle cells of their window through it: most of
  /// a window near a wall is free, and reading every flag was a third of a robot-sized maze's
  /// query.
  std::vector<int> next_obstacle_;
  const int* nextObstacleRow(int row) const
  {
    return &next_obstacle_[static_cast<std::size_t>(row) * (width_ + 1)];
  }
  OccupancyGrid cell_map_;
};

}  // namespace diff_drive_nav
