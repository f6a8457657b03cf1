/// \file
/// The probabilistic roadmap of SPEC §2 on OMPL: a 2D state space over the map, a validity
/// checker and a motion validator on the exact clearance (ClearanceField: the disc of
/// robot_radius + safety_margin touches no obstacle cell), a roadmap built once per map (nodes
/// at the convex corners of the grown obstacles, medial-axis and uniform samples) and reused for
/// every query, A* on it, the free grid's connected components (an unconnected pair fails at
/// once, a connected one always gets a path: the roadmap is repaired along a grid path where it
/// lacks one), growth when neither applies, and a deterministic shortcut of the path.
/// ROS-free; OMPL stays behind the implementation.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "diff_drive_nav/core/inflation.h"
#include "diff_drive_nav/core/occupancy_grid.h"
#include "diff_drive_nav/core/types.h"

namespace diff_drive_nav
{
/// Parameters of the roadmap (config/prm_planner.yaml; CONTRACT.md names).
struct PrmParams
{
  int num_samples = 500;           ///< ~num_samples: N, roadmap nodes of the first build, >= 1
  int max_samples = 16000;         ///< ~max_samples: the roadmap doubles up to this, >= num_samples
  int max_neighbors = 15;          ///< ~max_neighbors: k nearest tried per node, >= 0 (0: no limit)
  double connection_radius = 0.0;  ///< ~connection_radius: longest edge [m], >= 0 (0: no limit)
  int seed = 1;                    ///< ~seed: of the sampler, so plans are reproducible
  bool simplify_path = true;       ///< ~simplify_path: shortcut the roadmap path
  int max_simplify_rounds = 8;     ///< ~max_simplify_rounds: densify + shortcut passes, >= 0

  /// Throws std::invalid_argument naming the parameter that breaks its rule (also when both
  /// max_neighbors and connection_radius are 0, which would connect every pair).
  void validate() const;
};

/// The prm_planner node's frames and tf wait (config/prm_planner.yaml), besides PrmParams and
/// InflationParams; plain data here so that they are checked and tested without ROS.
struct PrmPlannerNodeParams
{
  std::string global_frame = "map";       ///< ~global_frame: frame of the map and the plan
  std::string robot_frame = "base_link";  ///< ~robot_frame: the robot, for the start pose
  double transform_timeout = 0.5;         ///< ~transform_timeout: wait for tf [s], > 0

  /// Throws std::invalid_argument naming the parameter that breaks its rule.
  void validate() const;
};

/// Outcome of one query.
struct PlanResult
{
  bool success = false;
  std::string failure_reason;     ///< Why there is no plan (empty on success)
  std::vector<Pose2D> waypoints;  ///< Map frame: the start pose first, the goal pose last;
                                  ///< inner poses face along their outgoing segment [m, rad]
  double length = 0.0;            ///< Sum of the segment lengths [m]
  std::size_t roadmap_nodes = 0;  ///< Roadmap size after the query (without start and goal)
  std::size_t roadmap_edges = 0;
  int roadmap_growths = 0;          ///< Times the roadmap was grown during this query
  bool left_inflated_zone = false;  ///< The start was within robot_radius of an obstacle
  bool goal_replaced = false;  ///< The goal was not admissible; the last waypoint is the nearest
                               ///< admissible point within the tolerance
};

/// What PrmPlanner::updateMap() did with the roadmap.
struct MapUpdateStats
{
  bool rebuilt = false;               ///< The roadmap was built anew (rebuild_reason says why)
  std::string rebuild_reason;         ///< Empty when the roadmap followed the change
  std::size_t changed_cells = 0;      ///< Cells whose obstacle flag changed (outside: obstacle)
  std::size_t affected_cells = 0;     ///< Free cells within reach of a changed cell
  std::size_t free_cells = 0;         ///< Free cells of the new map (admissible centre)
  std::size_t kept_nodes = 0;         ///< Nodes taken over from the previous roadmap
  std::size_t removed_nodes = 0;      ///< Nodes of the previous roadmap within reach of a change
  std::size_t added_nodes = 0;        ///< Nodes placed in the affected region (or all, rebuilt)
  std::size_t kept_edges = 0;         ///< Edges taken over
  std::size_t removed_edges = 0;      ///< Edges of the previous roadmap dropped
  std::size_t reconnected_edges = 0;  ///< Edges added between kept nodes and the new ones
  double map_seconds = 0.0;      ///< CPU: clearance field, grid moves, components, landmarks [s]
  double roadmap_seconds = 0.0;  ///< CPU: the roadmap's update or build [s]
};

/// The PRM on one map. Construction inflates the map; the roadmap is built by buildRoadmap()
/// (or the first plan()) and kept for every later query of this map.
class PrmPlanner
{
public:
  /// \throws std::invalid_argument naming the parameter that breaks its rule
  PrmPlanner(const OccupancyGrid& map, const InflationParams& inflation, const PrmParams& params);
  ~PrmPlanner();
  PrmPlanner(const PrmPlanner&) = delete;
  PrmPlanner& operator=(const PrmPlanner&) = delete;

  /// The configuration grid (ClearanceField::cellMap()): 0 where a cell's centre is admissible,
  /// kPartlyFreeCell where some of its points may be, kInflatedCell where none is, 100 obstacles.
  const OccupancyGrid& inflatedMap() const;

  /// Adds the corner nodes (first time) and samples num_samples nodes (if fewer were sampled)
  /// and connects them.
  void buildRoadmap();

  /// Follows a changed map (the mapping localizer's every update) without a full rebuild where
  /// it can: the changed cells are those whose obstacle flag differs (the outside of the old
  /// map counting as obstacle), the clearance field and the grid's components are computed
  /// again for the new map, the roadmap keeps its nodes farther than kNodeReach beyond the
  /// required clearance from every changed cell and its edges farther than kEdgeReach beyond
  /// it from every cell that became an obstacle, and the affected region is sampled again with
  /// the same kinds of nodes (corners, bottlenecks, medial, narrow, uniform) at a full build's
  /// density and reconnected. The new map may have another size or origin when it contains the
  /// old one shifted by whole cells (the mapping localizer grows its grid so); otherwise, when
  /// the roadmap was not built yet, or when the affected region exceeds kMaxAffectedShare of
  /// the free cells, the roadmap is built anew. Built aside: an exception leaves the planner as
  /// it was.
  /// \param on_inflated  Called with the new inflatedMap() before the roadmap is touched (the
  ///                     node publishes it at once)
  MapUpdateStats updateMap(const OccupancyGrid& map,
                           const std::function<void(const OccupancyGrid&)>& on_inflated = {});

  /// A roadmap node within this many cells beyond the required clearance of a changed cell is
  /// placed again: its admissibility, and the corner and bottleneck structure around it
  /// (kNarrowClearance), can change.
  static constexpr double kNodeReach = 4.0;
  /// An edge passing within this many cells beyond the required clearance of a cell that became
  /// an obstacle is dropped: the cell's square is within a cell diagonal of the centre distance.
  static constexpr double kEdgeReach = 1.5;
  /// Beyond this share of the free cells in the affected region the roadmap is built anew.
  static constexpr double kMaxAffectedShare = 0.5;

  /// Plans from start to goal (map frame). Start and goal are connected to the roadmap for this
  /// query only. A start within robot_radius of an obstacle (but not in one) first leaves the
  /// inflated zone by the shortest straight way. Start and goal in different components of the
  /// free grid fail at once ("no path: start and goal are not connected"); in one component the
  /// roadmap is repaired where it has no path (the new nodes are kept). Endpoints that see no grid
  /// cell fall back to doubling the samples up to max_samples.
  /// \param goal_tolerance  [m] As move_base: > 0 lets a goal in the inflation or an obstacle be
  ///                        replaced by the nearest admissible point within this distance; 0
  ///                        refuses such a goal with the reason
  PlanResult plan(const Pose2D& start, const Pose2D& goal, double goal_tolerance = 0.0);

  /// True when the robot's centre may be at this map-frame point (exact clearance).
  bool isAdmissible(const Point2D& point) const;
  /// Distance from the map-frame point to the nearest obstacle cell [m] (exact up to the
  /// required clearance + 1.5 cells, a lower bound beyond).
  double clearance(const Point2D& point) const;
  /// True when both points see a cell of the same connected component of the free grid.
  bool areConnected(const Point2D& a, const Point2D& b) const;
  /// Roadmap nodes placed deterministically: at the convex corners of the grown obstacles and
  /// at the bottlenecks of the medial axis (not sampled).
  std::size_t cornerNodeCount() const;

  /// Roadmap nodes in the map frame [m] (for display).
  std::vector<Point2D> roadmapNodes() const;
  /// Roadmap edges as index pairs into roadmapNodes().
  std::vector<std::pair<int, int>> roadmapEdges() const;

  /// True when every point of the straight segment between two map-frame points is admissible
  /// (exact clearance): the check every roadmap edge and shortcut passes.
  bool isSegmentFree(const Point2D& from, const Point2D& to) const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Length of a polyline [m].
double pathLength(const std::vector<Pose2D>& waypoints);

}  // namespace diff_drive_nav
