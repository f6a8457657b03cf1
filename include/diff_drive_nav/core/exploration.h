/// \file
/// Motion through unknown terrain and exploration (SPEC §5 third mode), ROS-free:
/// - findPathBlockage: does a map update block the rest of the trajectory being driven (the
///   move_base server replans when it does);
/// - extendToContain: a growing map padded with unknown cells so that a goal beyond what the
///   laser has seen can be planned to (unknown cells admissible);
/// - findFrontiers, reachableDistances, chooseFrontier: the frontiers of a map (known free cells
///   next to unknown ones), the nearest one reachable through known free space, minus those
///   blacklisted (the explorer node).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "diff_drive_nav/core/occupancy_grid.h"

namespace diff_drive_nav
{
/// Where the rest of a path is blocked.
struct PathBlockage
{
  bool blocked = false;
  std::size_t segment = 0;                          ///< Segment (index of its first point)
  Eigen::Vector2d point = Eigen::Vector2d::Zero();  ///< The first blocked sample [m]
};

/// Walks the rest of path, from its point nearest to `from` onwards, in steps of half a cell of
/// grid, and returns the first sample in a cell that is not free (isFree of core/corner_check.h:
/// off the grid, unknown or above kMaxFreeCellValue), as the corner check samples a trajectory
/// against the inflated map. When `from` itself is not free (a newly seen wall puts the robot in
/// its inflation), the blocked samples before the first free one are not reported: the planner
/// lets a path leave the inflated zone, and a replan would start there too.
/// \param path  Sampled path or trajectory in the grid's frame [m] (fewer than two points: never
///              blocked)
/// \param from  Where the robot (or its reference) is [m]
PathBlockage findPathBlockage(const std::vector<Eigen::Vector2d>& path, const Eigen::Vector2d& from,
                              const OccupancyGrid& grid);

/// grid grown, in whole cells and with unknown cells (-1), so that every point lies at least
/// margin inside it; grid itself (same origin, same cells) when they already do. The cells keep
/// their world position (the origin moves by whole cells). The grid's origin must not be
/// rotated (the localizer's and map_server's maps are not).
/// \throws std::invalid_argument for a non-finite point, a negative margin, a rotated grid or a
///         result larger than max_cells cells
OccupancyGrid extendToContain(const OccupancyGrid& grid, const std::vector<Eigen::Vector2d>& points,
                              double margin, std::size_t max_cells = 100000000);

/// A frontier: 8-connected known free cells that touch an unknown cell (4-neighbourhood).
struct Frontier
{
  std::vector<CellIndex> cells;
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();  ///< Mean of the cell centres [m]
};

/// How frontiers are found and chosen (the explorer's parameters; config/explorer.yaml).
struct FrontierParams
{
  /// ~occupied_threshold: cells >= this are walls; known free cells are in [0, this).
  int occupied_threshold = 65;
  /// ~min_frontier_size: frontiers of fewer cells are ignored (slits between wall cells) [cells]
  int min_frontier_size = 8;
  /// ~blacklist_radius: a blacklisted target excludes every frontier cell this near it [m]
  double blacklist_radius = 0.5;

  /// Throws std::invalid_argument naming the first parameter that breaks its rule.
  void validate() const;
};

/// Every frontier of map with at least min_frontier_size cells, largest first.
std::vector<Frontier> findFrontiers(const OccupancyGrid& map, const FrontierParams& params);

/// Path distance [m] of every cell from `from` through free cells of an inflated map (isFree),
/// 8-connected (diagonal steps sqrt(2) cells); -1 where no such path reaches. When from's own
/// cell is not free (the robot in the inflation), the search starts at the free cells within
/// escape_radius of it, at their straight-line distance. With known given (the map inflated was
/// made from, same size), its unknown cells are not crossed either: an inflated map that admits
/// unknown cells would otherwise reach through unseen space.
std::vector<double> reachableDistances(const OccupancyGrid& inflated, const Eigen::Vector2d& from,
                                       double escape_radius, const OccupancyGrid* known = nullptr);

/// The frontier chosen to drive to, and the point to drive to.
struct FrontierTarget
{
  std::size_t frontier = 0;                         ///< Index in the frontiers given
  Eigen::Vector2d point = Eigen::Vector2d::Zero();  ///< A reachable free cell's centre [m]
  double distance = 0.0;                            ///< Its path distance [m]
  /// The frontier cell's centre the target approaches [m]: point itself without a clear map
  Eigen::Vector2d frontier_point = Eigen::Vector2d::Zero();
};

/// The nearest (by path distance, reachableDistances) frontier cell that is free on inflated,
/// not within blacklist_radius of a blacklisted point; none when no frontier has such a cell.
/// inflated must have the size and origin of the map the frontiers come from.
///
/// With clear given (the map inflated with unknown cells as obstacles, same size), the target is
/// not the frontier cell itself but the reachable cell free on clear, within approach [m] of a
/// non-blacklisted frontier cell, of least path distance: a point that keeps the clearance from
/// the unknown cells as well, which may turn out to be walls once seen (a frontier cell borders
/// unknown ones by definition). frontier_point is then that frontier cell.
std::optional<FrontierTarget> chooseFrontier(
    const std::vector<Frontier>& frontiers, const OccupancyGrid& inflated,
    const std::vector<double>& distances, const std::vector<Eigen::Vector2d>& blacklist,
    const FrontierParams& params, const OccupancyGrid* clear = nullptr, double approach = 0.0);

/// The approach radius the explorer gives chooseFrontier [m]: clearance [m] and one and a half
/// cells [m/cell] more, since the inflation measures from cell centre to cell centre and a
/// frontier cell's centre lies half a cell from the unknown cell it borders; the diagonal
/// neighbours of the first clear cells are within it too.
double approachRadius(double clearance, double resolution);

/// True when some cell of some frontier lies within radius of point: the target of a goal is
/// still worth driving to.
bool frontierNear(const std::vector<Frontier>& frontiers, const OccupancyGrid& map,
                  const Eigen::Vector2d& point, double radius);

/// The explorer node's parameters (config/explorer.yaml; the same defaults).
struct ExplorerParams
{
  FrontierParams frontier;
  std::string global_frame = "map";       ///< ~global_frame: the map's and the goals' frame
  std::string robot_frame = "base_link";  ///< ~robot_frame
  /// ~target_clearance: a frontier target keeps this far from walls (the planner's
  /// robot_radius + safety_margin and some room: the planner must accept the goal) [m], > 0
  double target_clearance = 0.3;
  /// ~escape_radius: a robot standing within target_clearance of a wall searches from the free
  /// cells this near it [m], >= 0
  double escape_radius = 0.5;
  /// ~target_reach: a target is still open while a frontier cell lies this near it; when the
  /// map update closes it, the next frontier is chosen at once (no stop at a frontier that is
  /// seen already) [m], > 0
  double target_reach = 0.3;
  /// ~goal_timeout: a frontier goal not reached within this is cancelled and blacklisted [s]
  double goal_timeout = 120.0;
  /// ~update_period: frontiers are looked for at most this often [s], > 0
  double update_period = 1.0;
  bool return_to_start = true;  ///< ~return_to_start: when no frontier is left
  bool save_map = true;         ///< ~save_map: then call save_map_service
  std::string save_map_service = "localizer/save_map";  ///< ~save_map_service
  /// ~inflated_map_topic: the planner's inflated map; no goal goes out before it has come (a
  /// planner without a map aborts every goal at once, and each frontier would be blacklisted)
  std::string inflated_map_topic = "prm_planner/inflated_map";
  std::string map_file;  ///< ~map_file: the name given to it ('' = the localizer's default)

  /// Throws std::invalid_argument naming the first parameter that breaks its rule.
  void validate() const;
};

}  // namespace diff_drive_nav
