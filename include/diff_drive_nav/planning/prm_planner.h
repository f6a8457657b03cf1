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
