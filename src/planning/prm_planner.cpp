#include "diff_drive_nav/planning/prm_planner.h"

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/datastructures/NearestNeighborsGNATNoThreadSafety.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

#include "diff_drive_nav/core/angles.h"
#include "diff_drive_nav/core/robot_params.h"
#include "diff_drive_nav/planning/path_shortcut.h"
#include "grid_checkers.h"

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

/// Landmarks of the ALT heuristic (A*, landmarks, triangle inequality): graph distances from a
/// few roadmap nodes, computed once per roadmap, bound the remaining path far more tightly than
/// the straight line on maps with walls, so a query expands a fraction of the roadmap.
constexpr int kLandmarkCount = 16;

/// Start and goal look at this many times max_neighbors nearest nodes (keeping the first
/// max_neighbors visible ones): a query point in a narrow spot then still reaches the roadmap
/// without growing it, as a roadmap node there would only over time.
constexpr int kQueryCandidateFactor = 4;

constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// A roadmap node as the nearest-neighbour structure stores it (grid coordinates [cells]).
struct NodeRef
{
  int id;
  double x;
  double y;
  bool operator==(const NodeRef& other) const { return id == other.id; }
  bool operator!=(const NodeRef& other) const { return id != other.id; }
};

struct Edge
{
  int to;
  double length;  ///< [cells]
};

/// Straight-line distance; std::hypot's overflow care is not needed on map coordinates and
/// costs several times more in the roadmap's hot loops.
double distance(double ax, double ay, double bx, double by)
{
  const double dx = ax - bx, dy = ay - by;
  return std::sqrt(dx * dx + dy * dy);
}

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
    nearest.setDistanceFunction([](const NodeRef& a, const NodeRef& b)
                                { return distance(a.x, a.y, b.x, b.y); });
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
  /// Roadmap nodes a new point tries to connect to, nearest first.
  /// \param candidate_factor  Query points look at this many times max_neighbors candidates
  std::vector<NodeRef> connectionCandidates(const Point2D& p, int candidate_factor = 1) const
  {
    std::vector<NodeRef> candidates;
    const NodeRef query{-1, p.x, p.y};
    if (nearest.size() == 0)
      return candidates;
    if (params.max_neighbors > 0)
    {
      nearest.nearestK(query, static_cast<std::size_t>(candidate_factor) * params.max_neighbors,
                       candidates);
      if (connection_radius_cells > 0.0)
        candidates.erase(
            std::remove_if(candidates.begin(), candidates.end(),
                           [&](const NodeRef& n)
                           { return distance(n.x, n.y, p.x, p.y) > connection_radius_cells; }),
            candidates.end());
    }
    else
    {
      nearest.nearestR(query, connection_radius_cells, candidates);
    }
    return candidates;
  }

  /// The collision-free edges from p to its connection candidates, at most max_neighbors of
  /// them (when it is set), nearest first.
  std::vector<Edge> visibleEdges(const Point2D& p, int candidate_factor = 1) const
  {
    std::vector<Edge> edges;
    for (const NodeRef& candidate : connectionCandidates(p, candidate_factor))
    {
      const Point2D q{candidate.x, candidate.y};
      if (isMotionFree(p, q))
        edges.push_back({candidate.id, distance(q.x, q.y, p.x, p.y)});
      if (params.max_neighbors > 0 && static_cast<int>(edges.size()) >= params.max_neighbors)
        break;
    }
    return edges;
  }

  void addNode(const Point2D& p)
  {
    const int id = static_cast<int>(nodes.size());
    const std::vector<Edge> edges = visibleEdges(p);
    nodes.push_back(p);
    adjacency.emplace_back(edges);
    for (const Edge& edge : edges)
      adjacency[edge.to].push_back({id, edge.length});
    edge_count += edges.size();
    nearest.add(NodeRef{id, p.x, p.y});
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
    if (free_cells.empty() || static_cast<int>(nodes.size()) >= node_count)
      return;
    while (static_cast<int>(nodes.size()) < node_count)
      addNode(sampleFreePoint());
    placeLandmarks();
  }

  /// Roadmap distances from one node to every node (infinity when unreachable) [cells].
  std::vector<double> distancesFrom(int source) const
  {
    std::vector<double> distance(nodes.size(), kInfinity);
    using Entry = std::pair<double, int>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
    distance[source] = 0.0;
    open.push({0.0, source});
    while (!open.empty())
    {
      const auto [d, id] = open.top();
      open.pop();
      if (d > distance[id])
        continue;
      for (const Edge& edge : adjacency[id])
      {
        if (d + edge.length < distance[edge.to])
        {
          distance[edge.to] = d + edge.length;
          open.push({distance[edge.to], edge.to});
        }
      }
    }
    return distance;
  }

  /// Farthest-point landmarks: each next landmark is the reachable node farthest (in roadmap
  /// distance) from those chosen so far.
  void placeLandmarks()
  {
    const int n = static_cast<int>(nodes.size());
    landmark_count = std::min(kLandmarkCount, n);
    landmark_distance.assign(static_cast<std::size_t>(n) * landmark_count, kInfinity);
    std::vector<double> to_nearest_landmark(n, kInfinity);
    int next = 0;
    for (int l = 0; l < landmark_count; ++l)
    {
      const std::vector<double> distance = distancesFrom(next);
      for (int v = 0; v < n; ++v)
      {
        landmark_distance[v * landmark_count + l] = distance[v];
        to_nearest_landmark[v] = std::min(to_nearest_landmark[v], distance[v]);
      }
      double farthest = -1.0;
      for (int v = 0; v < n; ++v)
      {
        if (std::isfinite(to_nearest_landmark[v]) && to_nearest_landmark[v] > farthest)
        {
          farthest = to_nearest_landmark[v];
          next = v;
        }
      }
    }
  }

  /// Lower bound on the roadmap distance from node v to the goal: the straight line, or the
  /// triangle inequality |d(L, v) - d(L, goal)| at any landmark L that reaches both [cells].
  double remainingLowerBound(int v, const Point2D& goal,
                             const std::vector<double>& goal_landmark_distance) const
  {
    double bound = distance(nodes[v].x, nodes[v].y, goal.x, goal.y);
    const double* from_landmarks = &landmark_distance[static_cast<std::size_t>(v) * landmark_count];
    for (int l = 0; l < landmark_count; ++l)
      if (std::isfinite(from_landmarks[l]) && std::isfinite(goal_landmark_distance[l]))
        bound = std::max(bound, std::abs(from_landmarks[l] - goal_landmark_distance[l]));
    return bound;
  }

  // --- one query ----------------------------------------------------------------------------
  /// A* from `from` to `to` over the roadmap plus the two query points (ids n and n + 1).
  bool searchRoadmap(const Point2D& from, const Point2D& to, std::vector<Point2D>& path) const
  {
    const int n = static_cast<int>(nodes.size());
    const int start_id = n, goal_id = n + 1;
    const std::vector<Edge> start_edges = visibleEdges(from, kQueryCandidateFactor);
    std::unordered_map<int, double> goal_links;
    for (const Edge& edge : visibleEdges(to, kQueryCandidateFactor))
      goal_links[edge.to] = edge.length;
    if (start_edges.empty() || goal_links.empty())
      return false;

    // The goal's landmark distances through its links: the heuristic stays consistent.
    std::vector<double> goal_landmark_distance(landmark_count, kInfinity);
    for (const auto& [node, length] : goal_links)
      for (int l = 0; l < landmark_count; ++l)
        goal_landmark_distance[l] = std::min(goal_landmark_distance[l],
                                             landmark_distance[node * landmark_count + l] + length);

    auto point = [&](int id) { return id == start_id ? from : (id == goal_id ? to : nodes[id]); };
    auto heuristic = [&](int id)
    {
      if (id >= n)  // the start (straight line) or the goal itself
        return id == goal_id ? 0.0 : distance(from.x, from.y, to.x, to.y);
      return remainingLowerBound(id, to, goal_landmark_distance);
    };
    std::vector<double> cost(n + 2, kInfinity);
    std::vector<int> parent(n + 2, -1);
    struct Entry
    {
      double priority;  // cost + heuristic
      double cost;
      int id;
      bool operator>(const Entry& other) const { return priority > other.priority; }
    };
    std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
    cost[start_id] = 0.0;
    open.push({heuristic(start_id), 0.0, start_id});
    auto relax = [&](int from_id, int to_id, double length)
    {
      if (cost[from_id] + length < cost[to_id])
      {
        cost[to_id] = cost[from_id] + length;
        parent[to_id] = from_id;
        open.push({cost[to_id] + heuristic(to_id), cost[to_id], to_id});
      }
    };
    while (!open.empty())
    {
      const Entry entry = open.top();
      open.pop();
      const int id = entry.id;
      if (id == goal_id)
        break;
      if (entry.cost > cost[id])
        continue;  // a stale entry
      if (id == start_id)
      {
        for (const Edge& edge : start_edges)
          relax(id, edge.to, edge.length);
        continue;
      }
      for (const Edge& edge : adjacency[id])
        relax(id, edge.to, edge.length);
      const auto link = goal_links.find(id);
      if (link != goal_links.end())
        relax(id, goal_id, link->second);
    }
    if (parent[goal_id] < 0)
      return false;
    path.clear();
    for (int id = goal_id; id >= 0; id = parent[id])
      path.push_back(point(id));
    std::reverse(path.begin(), path.end());
    return true;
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
      return what + " " + formatPoint(pose) + " is closer than robot_radius to an obstacle";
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
                  " is closer than robot_radius to obstacles with no straight way out";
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
      const int size = static_cast<int>(nodes.size());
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
  ompl::NearestNeighborsGNATNoThreadSafety<NodeRef> nearest;
  std::vector<int> free_cells;  ///< Indices of the free cells of inflated, for sampling
  std::vector<Point2D> nodes;   ///< Roadmap nodes [cells]
  std::vector<std::vector<Edge>> adjacency;
  std::size_t edge_count = 0;
  int landmark_count = 0;
  std::vector<double> landmark_distance;  ///< [node * landmark_count + l]: d(L_l, node) [cells]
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
  result.failure_reason =
      impl.queryProblem(start, start_grid, goal, goal_grid, from, result.left_inflated_zone);
  if (!result.failure_reason.empty())
    return result;

  buildRoadmap();
  std::vector<Point2D> path;
  const bool found = impl.searchGrowingRoadmap(from, goal_grid, path, result.roadmap_growths);
  result.roadmap_nodes = impl.nodes.size();
  result.roadmap_edges = impl.edge_count;
  if (!found)
  {
    result.failure_reason =
        "no path from " + formatPoint(start) + " to " + formatPoint(goal) +
        " on a roadmap of max_samples = " + std::to_string(impl.params.max_samples) + " nodes";
    return result;
  }
  if (impl.params.simplify_path)
    path = simplifyPath(
        path, [&](const Point2D& a, const Point2D& b) { return impl.isMotionFree(a, b); },
        impl.params.max_simplify_rounds);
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
  nodes.reserve(impl_->nodes.size());
  for (const Point2D& p : impl_->nodes)
  {
    const Pose2D world = impl_->toWorld(p, 0.0);
    nodes.push_back({world.x, world.y});
  }
  return nodes;
}

std::vector<std::pair<int, int>> PrmPlanner::roadmapEdges() const
{
  std::vector<std::pair<int, int>> edges;
  edges.reserve(impl_->edge_count);
  for (int from = 0; from < static_cast<int>(impl_->adjacency.size()); ++from)
    for (const Edge& edge : impl_->adjacency[from])
      if (from < edge.to)
        edges.emplace_back(from, edge.to);
  return edges;
}

bool PrmPlanner::isSegmentFree(const Point2D& from, const Point2D& to) const
{
  return impl_->isMotionFree(impl_->toGrid(from.x, from.y), impl_->toGrid(to.x, to.y));
}

}  // namespace diff_drive_nav
