/// \file
/// The probabilistic roadmap of SPEC §2 on OMPL: a 2D state space over the map, a validity
/// checker on the inflated grid, a motion validator that walks every cell a segment touches
/// (supercover line), a roadmap built once per map and reused for every query, A* on it,
/// roadmap growth when a query fails, and a deterministic shortcut of the path.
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
/// A point of the plane [m].
struct Point2D
{
  double x = 0.0;  ///< [m]
  double y = 0.0;  ///< [m]
};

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

  /// The configuration space: the map inflated by robot_radius (see inflate()).
  const OccupancyGrid& inflatedMap() const;

  /// Samples num_samples nodes (if the roadmap is smaller) and connects them.
  void buildRoadmap();

  /// Plans from start to goal (map frame). Start and goal are connected to the roadmap for this
  /// query only. A start within robot_radius of an obstacle (but not in one) first leaves the
  /// inflated zone by the shortest straight way. When the roadmap holds no path, it doubles up
  /// to max_samples and tries again; the grown roadmap is kept.
  PlanResult plan(const Pose2D& start, const Pose2D& goal);

  /// Roadmap nodes in the map frame [m] (for display).
  std::vector<Point2D> roadmapNodes() const;
  /// Roadmap edges as index pairs into roadmapNodes().
  std::vector<std::pair<int, int>> roadmapEdges() const;

  /// True when the straight segment between two map-frame points stays in free space of the
  /// inflated map (every cell it touches is free): the check every roadmap edge and shortcut
  /// passes.
  bool isSegmentFree(const Point2D& from, const Point2D& to) const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Length of a polyline [m].
double pathLength(const std::vector<Pose2D>& waypoints);

}  // namespace diff_drive_nav
