#include "diff_drive_nav/planning/prm_planner.h"

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <sstream>
#include <stdexcept>

#include "diff_drive_nav/core/angles.h"
#include "diff_drive_nav/core/robot_params.h"
#include "diff_drive_nav/planning/path_shortcut.h"
#include "grid_checkers.h"
#include "roadmap.h"

namespace ob = ompl::base;

namespace diff_drive_nav
{
namespace
{
/// How far inside a free cell the exit point of the inflated zone is put, so that it lies in
/// that cell and not on its border [cells].
constexpr double kExitInset = 1e-3;

/// Cells beyond robot_radius searched for the way out of the inflated zone [cells].
constexpr int kExitSearchMargin = 2;

/// Simplified paths merge inner waypoints closer than this where the merged corner's segments
/// are free [cells].
constexpr double kMinWaypointSpacing = 2.0;

/// Start and goal look at this many times max_neighbors nearest nodes (keeping the first
/// max_neighbors visible ones): a query point in a narrow spot then still reaches the roadmap
/// without growing it, as a roadmap node there would only over time.
constexpr int kQueryCandidateFactor = 4;

std::string formatPoint(const Pose2D& pose)
{
  std::ostringstream text;
  text.precision(3);
  text << std::fixed << "(" << pose.x << ", " << pose.y << ")";
  return text.str();
}
}  // namespace

void PrmParams::validate() const
{
  requirePositive("num_samples", num_samples);
  if (max_samples < num_samples)
    throw std::invalid_argument("max_samples = " + std::to_string(max_samples) +
                                ": must be >= num_samples = " + std::to_string(num_samples));
  requireNonNegative("max_neighbors", max_neighbors);
  requireNonNegative("connection_radius", connection_radius);
  if (max_neighbors == 0 && connection_radius == 0.0)
    throw std::invalid_argument(
        "max_neighbors = 0 and connection_radius = 0: set at least one of them > 0");
  requireNonNegative("max_simplify_rounds", max_simplify_rounds);
}

void PrmPlannerNodeParams::validate() const
{
  if (global_frame.empty())
    throw std::invalid_argument("global_frame: must not be empty");
  if (robot_frame.empty())
    throw std::invalid_argument("robot_frame: must not be empty");
  requirePositive("transform_timeout", transform_timeout);
}

double pathLength(const std::vector<Pose2D>& waypoints)
{
  double length = 0.0;
  for (std::size_t i = 1; i < waypoints.size(); ++i)
    length += std::hypot(waypoints[i].x - waypoints[i - 1].x, waypoints[i].y - waypoints[i - 1].y);
  return length;
}

struct PrmPlanner::Impl
{
  Impl(const OccupancyGrid& map, const InflationParams& inflation, const PrmParams& prm)
      : inflated(inflate(map, inflation)),
        params(prm),
        robot_radius_cells(inflation.robot_radius / map.resolution()),
        connection_radius_cells(prm.connection_radius / map.resolution()),
        rng(static_cast<std::uint_fast32_t>(prm.seed))
  {
    auto space = std::make_shared<ob::RealVectorStateSpace>(2);
    ob::RealVectorBounds bounds(2);
    bounds.setLow(0, 0.0);
    bounds.setHigh(0, std::max(1, inflated.width()));
    bounds.setLow(1, 0.0);
    bounds.setHigh(1, std::max(1, inflated.height()));
    space->setBounds(bounds);
    si = std::make_shared<ob::SpaceInformation>(space);
    si->setStateValidityChecker(std::make_shared<GridValidityChecker>(si, inflated));
    si->setMotionValidator(std::make_shared<SupercoverMotionValidator>(si, inflated));
    si->setup();
    scratch_from = si->allocState();
    scratch_to = si->allocState();
    for (int i = 0; i < static_cast<int>(inflated.data().size()); ++i)
      if (isFreeValue(inflated.data()[i]))
        free_cells.push_back(i);
  }

  ~Impl()
  {
    si->freeState(scratch_from);
    si->freeState(scratch_to);
  }

  // --- frames: the planner works in grid coordinates [cells] -------------------------------
  Point2D toGrid(double x, double y) const
  {
    Point2D p;
    inflated.worldToGrid(x, y, p.x, p.y);
    return p;
  }

  Pose2D toWorld(const Point2D& p, double theta) const
  {
    const Pose2D& origin = inflated.origin();
    const double res = inflated.resolution();
    const double c = std::cos(origin.theta), s = std::sin(origin.theta);
    return {origin.x + res * (c * p.x - s * p.y), origin.y + res * (s * p.x + c * p.y), theta};
  }

  // --- collision checks through OMPL -------------------------------------------------------
  bool isFree(const Point2D& p) const
  {
    setState(scratch_from, p);
    return si->isValid(scratch_from);
  }

  bool isMotionFree(const Point2D& a, const Point2D& b) const
  {
    setState(scratch_from, a);
    setState(scratch_to, b);
    return si->checkMotion(scratch_from, scratch_to);
  }

  static void setState(ob::State* state, const Point2D& p)
  {
    auto* values = state->as<ob::RealVectorStateSpace::StateType>()->values;
    values[0] = p.x;
    values[1] = p.y;
  }

  // --- the roadmap --------------------------------------------------------------------------
  ConnectionRule connectionRule(int candidate_factor) const
  {
    return {params.max_neighbors, connection_radius_cells, candidate_factor};
  }

  SegmentCheck motionCheck() const
  {
    return [this](const Point2D& a, const Point2D& b) { return isMotionFree(a, b); };
  }

  /// A uniform sample of the free space: a uniformly chosen free cell, a uniform point in it.
  Point2D sampleFreePoint()
  {
    const int cell = free_cells[rng.uniformInt(0, static_cast<int>(free_cells.size()) - 1)];
    const int col = cell % inflated.width();
    const int row = cell / inflated.width();
    return {col + rng.uniformReal(0.0, 1.0), row + rng.uniformReal(0.0, 1.0)};
  }

  void growTo(int node_count)
  {
    if (free_cells.empty() || static_cast<int>(roadmap.size()) >= node_count)
      return;
    const ConnectionRule rule = connectionRule(1);
    const SegmentCheck is_free = motionCheck();
    while (static_cast<int>(roadmap.size()) < node_count)
    {
      const Point2D p = sampleFreePoint();
      roadmap.addNode(p, roadmap.visibleEdges(p, rule, is_free));
    }
    roadmap.placeLandmarks();
  }

  /// The roadmap path from `from` to `to`, both joined to the roadmap for this query only.
  bool searchRoadmap(const Point2D& from, const Point2D& to, std::vector<Point2D>& path) const
  {
    const ConnectionRule rule = connectionRule(kQueryCandidateFactor);
    const SegmentCheck is_free = motionCheck();
    return roadmap.shortestPath(from, roadmap.visibleEdges(from, rule, is_free), to,
                                roadmap.visibleEdges(to, rule, is_free), path);
  }

  /// The nearest point of free space a start inside the inflated zone reaches by a straight
  /// segment that crosses no obstacle cell.
  bool findZoneExit(const Point2D& start, Point2D& exit) const
  {
    const int reach = static_cast<int>(std::ceil(robot_radius_cells)) + kExitSearchMargin;
    const int start_col = static_cast<int>(std::floor(start.x));
    const int start_row = static_cast<int>(std::floor(start.y));
    std::vector<std::pair<double, Point2D>> candidates;
    for (int row = start_row - reach; row <= start_row + reach; ++row)
    {
      for (int col = start_col - reach; col <= start_col + reach; ++col)
      {
        if (!inflated.contains({col, row}) || !isFreeValue(inflated.at({col, row})))
          continue;
        const Point2D nearest_in_cell{std::clamp(start.x, col + kExitInset, col + 1 - kExitInset),
                                      std::clamp(start.y, row + kExitInset, row + 1 - kExitInset)};
        candidates.push_back({std::hypot(nearest_in_cell.x - start.x, nearest_in_cell.y - start.y),
                              nearest_in_cell});
      }
    }
    std::sort(candidates.begin(), candidates.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
    const auto is_not_obstacle = [](std::int8_t value) { return value != kOccupiedCell; };
    for (const auto& candidate : candidates)
    {
      if (isSegmentAllowed(inflated, start.x, start.y, candidate.second.x, candidate.second.y,
                           is_not_obstacle))
      {
        exit = candidate.second;
        return true;
      }
    }
    return false;
  }

  /// Empty when the point may be a goal or start; otherwise why not.
  std::string endpointProblem(const std::string& what, const Pose2D& pose,
                              const Point2D& grid_point, bool may_be_in_zone) const
  {
    const CellIndex cell{static_cast<int>(std::floor(grid_point.x)),
                         static_cast<int>(std::floor(grid_point.y))};
    if (!std::isfinite(grid_point.x) || !std::isfinite(grid_point.y) || !inflated.contains(cell))
      return what + " " + formatPoint(pose) + " is off the map";
    const std::int8_t value = inflated.at(cell);
    if (value == kOccupiedCell)
      return what + " " + formatPoint(pose) + " is in an obstacle";
    if (value == kInflatedCell && !may_be_in_zone)
      return what + " " + formatPoint(pose) +
             " is within the inflation (robot_radius + safety margin) of an obstacle";
    return "";
  }

  /// Empty when the query can be planned (then `from` is where the roadmap part starts: the
  /// start, or its way out of the inflated zone); otherwise why not.
  std::string queryProblem(const Pose2D& start, const Point2D& start_grid, const Pose2D& goal,
                           const Point2D& goal_grid, Point2D& from, bool& left_inflated_zone) const
  {
    std::string problem = endpointProblem("start", start, start_grid, true);
    if (problem.empty())
      problem = endpointProblem("goal", goal, goal_grid, false);
    if (problem.empty() && !isFree(start_grid))
    {
      left_inflated_zone = findZoneExit(start_grid, from);
      if (!left_inflated_zone)
        problem = "start " + formatPoint(start) +
                  " is within the inflation (robot_radius + safety margin) of obstacles with no "
                  "straight way out";
    }
    return problem;
  }

  /// The straight segment when it is free, else the roadmap path; the roadmap doubles (up to
  /// max_samples) while there is none.
  bool searchGrowingRoadmap(const Point2D& from, const Point2D& to, std::vector<Point2D>& path,
                            int& growths)
  {
    if (isMotionFree(from, to))
    {
      path = {from, to};
      return true;
    }
    while (!searchRoadmap(from, to, path))
    {
      const int size = static_cast<int>(roadmap.size());
      if (size >= params.max_samples || free_cells.empty())
        return false;
      growTo(std::min(2 * size, params.max_samples));
      ++growths;
    }
    return true;
  }

  /// Map-frame poses of a grid path: the start and goal poses exactly, inner points facing
  /// along their outgoing segment.
  std::vector<Pose2D> toWaypoints(const std::vector<Point2D>& path, const Pose2D& start,
                                  const Pose2D& goal) const
  {
    std::vector<Pose2D> waypoints{start};
    for (std::size_t i = 1; i + 1 < path.size(); ++i)
    {
      const double grid_heading = std::atan2(path[i + 1].y - path[i].y, path[i + 1].x - path[i].x);
      waypoints.push_back(toWorld(path[i], wrapAngle(grid_heading + inflated.origin().theta)));
    }
    waypoints.push_back(goal);
    return waypoints;
  }

  OccupancyGrid inflated;
  PrmParams params;
  double robot_radius_cells;
  double connection_radius_cells;
  ompl::RNG rng;
  ob::SpaceInformationPtr si;
  ob::State* scratch_from = nullptr;
  ob::State* scratch_to = nullptr;
  std::vector<int> free_cells;  ///< Indices of the free cells of inflated, for sampling
  Roadmap roadmap;
};

PrmPlanner::PrmPlanner(const OccupancyGrid& map, const InflationParams& inflation,
                       const PrmParams& params)
{
  inflation.validate();
  params.validate();
  // OMPL reports every SpaceInformation set-up at INFO; only its warnings matter here.
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  impl_ = std::make_unique<Impl>(map, inflation, params);
}

PrmPlanner::~PrmPlanner() = default;

const OccupancyGrid& PrmPlanner::inflatedMap() const
{
  return impl_->inflated;
}

void PrmPlanner::buildRoadmap()
{
  impl_->growTo(impl_->params.num_samples);
}

PlanResult PrmPlanner::plan(const Pose2D& start, const Pose2D& goal)
{
  Impl& impl = *impl_;
  PlanResult result;
  const Point2D start_grid = impl.toGrid(start.x, start.y);
  const Point2D goal_grid = impl.toGrid(goal.x, goal.y);
  Point2D from = start_grid;  // where the roadmap part begins
  if (impl.free_cells.empty())
  {
    // A 1 x 1 map, an all-unknown or an all-occupied one: no goal can ever be free.
    result.failure_reason =
        "the map has no free cell once inflated by robot_radius + safety_margin (" +
        std::to_string(impl.inflated.width()) + " x " + std::to_string(impl.inflated.height()) +
        " cells; unknown cells count as obstacles unless allow_unknown): nothing can be planned "
        "on it";
    return result;
  }
  result.failure_reason =
      impl.queryProblem(start, start_grid, goal, goal_grid, from, result.left_inflated_zone);
  if (!result.failure_reason.empty())
    return result;

  buildRoadmap();
  std::vector<Point2D> path;
  const bool found = impl.searchGrowingRoadmap(from, goal_grid, path, result.roadmap_growths);
  result.roadmap_nodes = impl.roadmap.size();
  result.roadmap_edges = impl.roadmap.edgeCount();
  if (!found)
  {
    result.failure_reason =
        "no path from " + formatPoint(start) + " to " + formatPoint(goal) +
        " on a roadmap of max_samples = " + std::to_string(impl.params.max_samples) + " nodes";
    return result;
  }
  if (impl.params.simplify_path)
  {
    const SegmentCheck is_free = impl.motionCheck();
    path = mergeCloseVertices(simplifyPath(path, is_free, impl.params.max_simplify_rounds),
                              kMinWaypointSpacing, is_free);
  }
  if (result.left_inflated_zone)
    path.insert(path.begin(), start_grid);
  result.waypoints = impl.toWaypoints(path, start, goal);
  result.length = pathLength(result.waypoints);
  result.success = true;
  return result;
}

std::vector<Point2D> PrmPlanner::roadmapNodes() const
{
  std::vector<Point2D> nodes;
  nodes.reserve(impl_->roadmap.size());
  for (const Point2D& p : impl_->roadmap.nodes())
  {
    const Pose2D world = impl_->toWorld(p, 0.0);
    nodes.push_back({world.x, world.y});
  }
  return nodes;
}

std::vector<std::pair<int, int>> PrmPlanner::roadmapEdges() const
{
  std::vector<std::pair<int, int>> edges;
  const auto& adjacency = impl_->roadmap.adjacency();
  edges.reserve(impl_->roadmap.edgeCount());
  for (int from = 0; from < static_cast<int>(adjacency.size()); ++from)
    for (const Roadmap::Edge& edge : adjacency[from])
      if (from < edge.to)
        edges.emplace_back(from, edge.to);
  return edges;
}

bool PrmPlanner::isSegmentFree(const Point2D& from, const Point2D& to) const
{
  return impl_->isMotionFree(impl_->toGrid(from.x, from.y), impl_->toGrid(to.x, to.y));
}

}  // namespace diff_drive_nav
