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
#include "diff_drive_nav/core/cpu_time.h"
#include "diff_drive_nav/core/supercover_line.h"
#include "diff_drive_nav/core/validation.h"
#include "diff_drive_nav/planning/path_shortcut.h"
#include "grid_checkers.h"
#include "roadmap.h"

namespace ob = ompl::base;

namespace diff_drive_nav
{
namespace
{
/// Cells beyond the required clearance searched for the way out of the inflated zone [cells].
constexpr int kExitSearchMargin = 2;

/// Simplified paths merge inner waypoints closer than this where the merged corner's segments
/// are free [cells] ...
constexpr double kMinWaypointSpacing = 2.0;
/// ... or than this [m] on coarse maps: the merge is for the spline through the waypoints, whose
/// wiggles scale with the robot, not with the cell; on 1 m cells two cells would merge the
/// corner pairs of every corridor bend and lengthen taut paths by 4-5 % in 1-cell mazes.
constexpr double kMinWaypointSpacingMetres = 0.1;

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
  requireAtLeast("max_samples", max_samples, num_samples, "num_samples");
  requireNonNegative("max_neighbors", max_neighbors);
  requireNonNegative("connection_radius", connection_radius);
  if (max_neighbors == 0 && connection_radius == 0.0)
    throw std::invalid_argument(
        "max_neighbors = 0 and connection_radius = 0: set at least one of them > 0");
  requireNonNegative("max_simplify_rounds", max_simplify_rounds);
}

void PrmPlannerNodeParams::validate() const
{
  requireNonEmpty("global_frame", global_frame, "a frame");
  requireNonEmpty("robot_frame", robot_frame, "a frame");
  requirePositive("transform_timeout", transform_timeout);
}

double pathLength(const std::vector<Pose2D>& waypoints)
{
  double length = 0.0;  // square roots: std::hypot's overflow care costs several times more
  for (std::size_t i = 1; i < waypoints.size(); ++i)
  {
    const double dx = waypoints[i].x - waypoints[i - 1].x, dy = waypoints[i].y - waypoints[i - 1].y;
    length += std::sqrt(dx * dx + dy * dy);
  }
  return length;
}

/// The eight grid moves; bit k of a cell's move mask: the segment from its centre to the centre
/// of the neighbour (col + kMoveCol[k], row + kMoveRow[k]) is admissible.
constexpr int kMoveCol[8] = {1, 1, 0, -1, -1, -1, 0, 1};
constexpr int kMoveRow[8] = {0, 1, 1, 1, 0, -1, -1, -1};

constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// simplifyPath stops when a round gains less than this fraction of the length.
constexpr double kSimplifyTolerance = 1e-3;

/// Corner nodes sit on the bisector of a convex obstacle corner, this far beyond the required
/// clearance, so that edges tangent to the grown corner pass its check [cells].
constexpr double kCornerNodeOffset = 0.05;
/// ... but no farther than this times the required clearance, nor nearer than
/// kMinCornerNodeOffset: around a point robot's square corner every taut line through the node
/// keeps the node's distance, so the node hugs the corner (at 0.05 cells the paths of a 1-cell
/// maze came out 0.5 % long before the corner cuts, which then took 40 checks per vertex).
constexpr double kCornerNodeOffsetPerClearance = 0.05;
constexpr double kMinCornerNodeOffset = 0.002;

/// The landmarks are placed again once repairs have grown the roadmap by this factor.
constexpr double kLandmarkRefresh = 1.1;

/// A simplified roadmap path longer than this times the straight line is checked against the
/// pulled grid path (a roadmap that lacks a passage takes a detour through another one); the
/// shorter is taken and a better grid path is kept in the roadmap.
constexpr double kDetourCheckRatio = 1.2;
/// ... and longer than this times the grid landmarks' lower bound of the octile grid distance
/// (any-angle paths are no longer than octile ones: a roadmap path within this of the bound
/// has no detour worth a grid search).
constexpr double kDetourOverGridBound = 1.03;
/// Grid landmarks of that bound (octile Dijkstra over the grid once per map each).
constexpr int kGridLandmarks = 4;

/// The grid path is kept as roadmap nodes when it is shorter by more than this fraction.
constexpr double kDetourGain = 0.01;

/// Sampled nodes look at this many times max_neighbors nearest nodes (keeping the first
/// max_neighbors visible ones): next to walls the nearest are often behind them, and the samples
/// are what joins the corner nodes of a room.
constexpr int kSampleCandidateFactor = 3;

/// Bottleneck nodes: at most one per square block of this many cells, or of half the required
/// clearance when larger.
constexpr double kBottleneckSpacing = 2.0;
/// No bottleneck node where a corner node is within its clearance beyond the required one plus
/// this [cells].
constexpr double kBottleneckCornerDistance = 1.5;

/// Corner nodes at most: one per this many grid cells, or kMinCornerBudget. Every corner counts
/// on cluttered maps: thinned to one per 8 cells, paths on 20 % random obstacles came out 2.2 %
/// (30 %: 3.0 %) longer than the any-angle optimum at the median, in the wrong homotopy class
/// between obstacles left without a node; only a map with more corners than free cells thins.
constexpr std::size_t kFreeCellsPerCorner = 1;
constexpr std::size_t kMinCornerBudget = 1000;

/// Shares of the sampled nodes drawn from the medial axis (ridge cells of the distance
/// transform) and from its narrow part (ridge cells with at most kNarrowClearance more than the
/// required clearance: doors, corridors); the rest is uniform.
constexpr double kMedialShare = 0.3;
constexpr double kNarrowShare = 0.3;
constexpr double kNarrowClearance = 2.5;

/// Start and goal look for a grid cell whose centre they see within this many cells (Chebyshev)
/// to learn their component.
constexpr int kAnchorReach = 2;

/// A map update keeps a grid cell's move mask this far beyond the required clearance from
/// every changed cell [cells] (above a cell diagonal and a half: see labelComponents).
constexpr double kMoveReuseReach = 2.5;

/// Two maps' grids line up when their resolutions agree to this share, their yaws to this
/// [rad] and their origins to this share of a cell.
constexpr double kGridAlignment = 1e-6;

/// Exit of the inflated zone and goal tolerance: directions tried around the point, radial step
/// [cells].
constexpr int kSearchDirections = 128;
constexpr double kSearchStep = 0.02;

/// What placed a roadmap node: a map update counts the sampled ones it keeps.
enum class NodeKind : std::uint8_t
{
  kCorner,
  kBottleneck,
  kSample,
  kRepair,  ///< A grid path kept by a repair or a detour check
};

struct PrmPlanner::Impl
{
  /// Per cell of this map, the squared distance [cells^2] from its centre to the nearest
  /// changed cell's centre, and to the nearest cell that became an obstacle.
  struct MapChange
  {
    std::vector<double> to_changed;
    std::vector<double> to_blocked;
    std::size_t changed_cells = 0;
    std::size_t freed_cells = 0;  ///< Changed cells that are no obstacle now
    /// to_blocked is exact up to this [cells] and infinite beyond (no new obstacle this near)
    double blocked_horizon = kInfinity;
  };

  Impl(const OccupancyGrid& map, const InflationParams& inflation_params, const PrmParams& prm)
      : inflation(inflation_params),
        field(map, inflation_params),
        inflated(field.cellMap()),
        params(prm),
        robot_radius_cells(field.requiredClearance()),
        merge_spacing_cells(
            std::min(kMinWaypointSpacing, kMinWaypointSpacingMetres / map.resolution())),
        connection_radius_cells(prm.connection_radius / map.resolution()),
        origin_cos(std::cos(inflated.origin().theta)),
        origin_sin(std::sin(inflated.origin().theta)),
        rng(static_cast<std::uint_fast32_t>(prm.seed)),
        roadmap(std::max(1, map.width()), std::max(1, map.height()))
  {
    auto space = std::make_shared<ob::RealVectorStateSpace>(2);
    ob::RealVectorBounds bounds(2);
    bounds.setLow(0, 0.0);
    bounds.setHigh(0, std::max(1, inflated.width()));
    bounds.setLow(1, 0.0);
    bounds.setHigh(1, std::max(1, inflated.height()));
    space->setBounds(bounds);
    si = std::make_shared<ob::SpaceInformation>(space);
    si->setStateValidityChecker(std::make_shared<ClearanceValidityChecker>(si, field));
    si->setMotionValidator(std::make_shared<ClearanceMotionValidator>(si, field));
    si->setup();
    scratch_from = si->allocState();
    scratch_to = si->allocState();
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
    return {origin.x + res * (origin_cos * p.x - origin_sin * p.y),
            origin.y + res * (origin_sin * p.x + origin_cos * p.y), theta};
  }

  // --- collision checks through OMPL -------------------------------------------------------
  bool isFree(const Point2D& p) const
  {
    setState(scratch_from, p);
    return si->isValid(scratch_from);
  }

  bool isMotionFree(const Point2D& a, const Point2D& b) const
  {
    // A necessary condition first, a few integer steps per cell: the segment touches no cell
    // where no point is admissible (kInflatedCell, obstacles, off the map). Most candidate
    // edges on cluttered maps end there, before the exact check.
    if (!visitSupercoverCells(a.x, a.y, b.x, b.y,
                              [this](const CellIndex& cell) {
                                return inflated.contains(cell) && inflated.at(cell) < kInflatedCell;
                              }))
      return false;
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

  // --- the free configuration grid: cells whose centre is admissible -----------------------
  int cellIndex(int col, int row) const { return row * inflated.width() + col; }
  bool isGridCell(int col, int row) const
  {
    return inflated.contains({col, row}) && inflated.at({col, row}) == kFreeCell;
  }
  static Point2D centre(int col, int row) { return {col + 0.5, row + 0.5}; }

  /// Move masks (centre-to-centre segments checked on the clearance field) and the connected
  /// components of the grid under them, once per map. After a map change (previous, offset,
  /// change given), the masks of cells farther than kMoveReuseReach beyond the required
  /// clearance from every changed cell are the previous map's: a move's check reads only the
  /// obstacles within the required clearance of its segment, the centres of those within
  /// the required clearance + a cell diagonal + half a cell diagonal.
  void labelComponents(const Impl* previous = nullptr, const CellIndex& offset = {},
                       const MapChange* change = nullptr)
  {
    const double reuse_reach = robot_radius_cells + kMoveReuseReach;
    const int width = inflated.width(), height = inflated.height();
    moves.assign(inflated.data().size(), 0);
    component.assign(inflated.data().size(), -1);
    const double trivially_free = robot_radius_cells + ClearanceField::kSlack + std::sqrt(2.0);
    for (int row = 0; row < height; ++row)
    {
      for (int col = 0; col < width; ++col)
      {
        if (!isGridCell(col, row))
          continue;
        free_cells.push_back(cellIndex(col, row));
        if (previous && change->to_changed[cellIndex(col, row)] > reuse_reach * reuse_reach)
        {
          const std::uint8_t old_moves =
              previous->moves[previous->cellIndex(col - offset.col, row - offset.row)];
          for (int k = 0; k < 4; ++k)
            if (old_moves & (1u << k))
            {
              moves[cellIndex(col, row)] |= static_cast<std::uint8_t>(1u << k);
              moves[cellIndex(col + kMoveCol[k], row + kMoveRow[k])] |=
                  static_cast<std::uint8_t>(1u << (k + 4));
            }
          continue;
        }
        for (int k = 0; k < 4; ++k)  // the other four are the neighbours' reverse moves
        {
          const int c = col + kMoveCol[k], r = row + kMoveRow[k];
          if (!isGridCell(c, r))
            continue;
          const bool free = (field.centreClearance(col, row) > trivially_free &&
                             field.centreClearance(c, r) > trivially_free) ||
                            field.isSegmentAdmissible(col + 0.5, row + 0.5, c + 0.5, r + 0.5);
          if (free)
          {
            moves[cellIndex(col, row)] |= static_cast<std::uint8_t>(1u << k);
            moves[cellIndex(c, r)] |= static_cast<std::uint8_t>(1u << (k + 4));
          }
        }
      }
    }
    int label = 0;
    std::vector<int> stack;
    for (int start : free_cells)
    {
      if (component[start] >= 0)
        continue;
      component[start] = label;
      stack.push_back(start);
      while (!stack.empty())
      {
        const int index = stack.back();
        stack.pop_back();
        for (int k = 0; k < 8; ++k)
        {
          if (!(moves[index] & (1u << k)))
            continue;
          const int next = index + kMoveRow[k] * width + kMoveCol[k];
          if (component[next] < 0)
          {
            component[next] = label;
            stack.push_back(next);
          }
        }
      }
      ++label;
    }
    // Ridge cells of the distance transform (a local maximum across one of the four axes):
    // the medial axis, where narrow passages have their only admissible points.
    for (int index : free_cells)
    {
      const int col = index % width, row = index / width;
      const double here = field.centreClearance(col, row);
      for (int k = 0; k < 4; ++k)
      {
        const int c0 = col + kMoveCol[k], r0 = row + kMoveRow[k];
        const int c1 = col - kMoveCol[k], r1 = row - kMoveRow[k];
        const auto value = [&](int c, int r) {
          return inflated.contains({c, r}) ? field.centreClearance(c, r) : 0.0;
        };
        if (here >= value(c0, r0) && here >= value(c1, r1))
        {
          ridge_cells.push_back(index);
          if (here <= robot_radius_cells + kNarrowClearance)
            narrow_cells.push_back(index);
          break;
        }
      }
    }
  }

  /// The grid cell a point sees (its own first, then the nearest within kAnchorReach), or -1.
  int anchorCell(const Point2D& p) const
  {
    const int col = static_cast<int>(std::floor(p.x)), row = static_cast<int>(std::floor(p.y));
    std::vector<std::pair<double, int>> candidates;
    for (int r = row - kAnchorReach; r <= row + kAnchorReach; ++r)
      for (int c = col - kAnchorReach; c <= col + kAnchorReach; ++c)
        if (isGridCell(c, r))
          candidates.push_back({distance(p, centre(c, r)), cellIndex(c, r)});
    std::sort(candidates.begin(), candidates.end());
    for (const auto& candidate : candidates)
    {
      const int c = candidate.second % inflated.width(), r = candidate.second / inflated.width();
      if (isMotionFree(p, centre(c, r)))
        return candidate.second;
    }
    return -1;
  }

  /// 8-connected A* on the grid's admissible moves between two cells; the cell centres.
  /// Octile distances over the grid's moves from one cell (infinity where unreached).
  ///
  /// Dial's buckets one cost unit wide (the cheapest move) instead of a heap: a cell's cost is
  /// final when its bucket is reached (from a cell of the same bucket a move lands in a later
  /// one), so the cells are taken in bucket order without a heap. The four searches with a
  /// binary heap were 37 % of bench_map_update's CPU on nav2_depot (they run at the first
  /// detour check after most map updates).
  std::vector<float> gridDistancesFrom(int source) const
  {
    const int width = inflated.width();
    std::vector<float> cost(inflated.data().size(), std::numeric_limits<float>::infinity());
    std::vector<std::uint8_t> done(inflated.data().size(), 0);
    std::vector<std::vector<int>> buckets(1);
    cost[source] = 0.0f;
    buckets[0].push_back(source);
    for (std::size_t bucket = 0; bucket < buckets.size(); ++bucket)
    {
      // No move lands in this bucket while it is taken: the loop may index it as it stands.
      for (std::size_t i = 0; i < buckets[bucket].size(); ++i)
      {
        const int index = buckets[bucket][i];
        if (done[index] || static_cast<std::size_t>(cost[index]) != bucket)
          continue;  // taken already from the earlier bucket its cost was lowered into
        done[index] = 1;
        const float d = cost[index];
        for (int k = 0; k < 8; ++k)
        {
          if (!(moves[index] & (1u << k)))
            continue;
          const int next = index + kMoveRow[k] * width + kMoveCol[k];
          const float next_cost = d + (k % 2 ? static_cast<float>(std::sqrt(2.0)) : 1.0f);
          if (next_cost < cost[next])
          {
            cost[next] = next_cost;
            const auto next_bucket = static_cast<std::size_t>(next_cost);
            if (next_bucket >= buckets.size())
              buckets.resize(next_bucket + 1);
            buckets[next_bucket].push_back(next);
          }
        }
      }
      std::vector<int>().swap(buckets[bucket]);
    }
    return cost;
  }

  /// Grid landmarks (farthest-point, per component reached): their octile distances bound the
  /// grid distance between two cells from below, |d(L, a) - d(L, b)|, for the detour check.
  void placeGridLandmarks() const
  {
    grid_landmarks_placed = true;
    grid_landmarks.clear();
    if (free_cells.empty())
      return;
    std::vector<float> nearest(inflated.data().size(), std::numeric_limits<float>::infinity());
    int next = free_cells.front();
    for (int l = 0; l < kGridLandmarks; ++l)
    {
      grid_landmarks.push_back(gridDistancesFrom(next));
      float farthest = -1.0f;
      for (int index : free_cells)
      {
        nearest[index] = std::min(nearest[index], grid_landmarks.back()[index]);
        if (std::isfinite(nearest[index]) && nearest[index] > farthest)
        {
          farthest = nearest[index];
          next = index;
        }
      }
    }
  }

  /// A lower bound of the octile grid distance between two grid cells of one component.
  double gridDistanceLowerBound(int a, int b) const
  {
    double bound = 0.0;
    // Placed at the first detour check of a map, not with the map: the four searches over the
    // whole grid were half of a map update's CPU time (nav2_depot revealed by a laser), and
    // most updates see no query with a detour.
    if (!grid_landmarks_placed)
      placeGridLandmarks();
    for (const std::vector<float>& d : grid_landmarks)
      if (std::isfinite(d[a]) && std::isfinite(d[b]))
        bound = std::max(bound, static_cast<double>(std::abs(d[a] - d[b])));
    return bound;
  }

  /// The 8-connected octile-optimal grid path between two cells (false when none). Not for two
  /// threads at once: it reuses grid_search.
  bool gridPath(int from, int to, std::vector<Point2D>& path) const
  {
    const int width = inflated.width();
    const auto octile = [&](int index)
    {
      const double dx = std::abs(index % width - to % width);
      const double dy = std::abs(index / width - to / width);
      return std::max(dx, dy) + (std::sqrt(2.0) - 1.0) * std::min(dx, dy);
    };
    GridSearch& search = grid_search;
    search.begin(inflated.data().size());
    const std::vector<double>& cost = search.cost;
    using Entry = GridSearch::Entry;
    const auto later = std::greater<Entry>();
    std::vector<Entry>& open = search.open;
    search.reach(from, 0.0, -1);
    open.push_back({octile(from), from});
    while (!open.empty())
    {
      std::pop_heap(open.begin(), open.end(), later);
      const auto [priority, index] = open.back();
      open.pop_back();
      if (index == to)
        break;
      const double index_cost = search.cost[index];
      if (priority > index_cost + octile(index) + 1e-9)
        continue;
      for (int k = 0; k < 8; ++k)
      {
        if (!(moves[index] & (1u << k)))
          continue;
        const int next = index + kMoveRow[k] * width + kMoveCol[k];
        const double next_cost = index_cost + (k % 2 ? std::sqrt(2.0) : 1.0);
        if (next_cost < cost[next])
        {
          search.reach(next, next_cost, index);
          open.push_back({next_cost + octile(next), next});
          std::push_heap(open.begin(), open.end(), later);
        }
      }
    }
    if (from != to && cost[to] == kInfinity)
      return false;
    path.clear();
    for (int index = to; index >= 0; index = index == from ? -1 : search.parent[index])
      path.push_back(centre(index % width, index / width));
    std::reverse(path.begin(), path.end());
    return true;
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

  /// An admissible point of a uniformly chosen cell of the list (a uniform point in it).
  bool samplePointIn(const std::vector<int>& cells, Point2D& p)
  {
    if (cells.empty())
      return false;
    const int cell = cells[rng.uniformInt(0, static_cast<int>(cells.size()) - 1)];
    const int col = cell % inflated.width();
    const int row = cell / inflated.width();
    p = {col + rng.uniformReal(0.0, 1.0), row + rng.uniformReal(0.0, 1.0)};
    if (!isFree(p))
      p = centre(col, row);  // grid cells have an admissible centre
    return true;
  }

  /// The bend of corner node i for Roadmap::addNode: a point robot's corners are exact square
  /// corners, where only taut edges can lie on a shortest path; a robot's grown corners are
  /// arcs the roadmap wraps with several edges through the node (0: no filter).
  int cornerBend(std::size_t i) const
  {
    return robot_radius_cells < kMinCornerNodeOffset ? corner_bends[i] : 0;
  }

  /// The corner nodes' distance beyond the required clearance [cells].
  double cornerNodeOffset() const
  {
    return std::clamp(kCornerNodeOffsetPerClearance * robot_radius_cells, kMinCornerNodeOffset,
                      kCornerNodeOffset);
  }

  /// For simplifyPath: true when v is a point robot's corner node that the path wraps taut
  /// (tangent along both segments, turning around the corner's obstacle cell): the node lies
  /// kMinCornerNodeOffset from the exact corner, so no cut can gain more than about that.
  bool isTightCorner(const Point2D& previous, const Point2D& v, const Point2D& next) const
  {
    if (robot_radius_cells >= kMinCornerNodeOffset)
      return false;  // rounded grown corners: the cuts pull the path around the arc
    const double offset = (robot_radius_cells + cornerNodeOffset()) / std::sqrt(2.0);
    for (int sx : {-1, 1})
    {
      for (int sy : {-1, 1})
      {
        const double cx = v.x - sx * offset, cy = v.y - sy * offset;
        const double col = std::round(cx), row = std::round(cy);
        if (std::abs(cx - col) > 1e-9 || std::abs(cy - row) > 1e-9)
          continue;
        const CellIndex obstacle{static_cast<int>(col) - (sx > 0 ? 1 : 0),
                                 static_cast<int>(row) - (sy > 0 ? 1 : 0)};
        if (!inflated.contains(obstacle) || inflated.at(obstacle) != kOccupiedCell)
          continue;
        const int bend = sx * sy;
        if (!Roadmap::isTaut(previous, bend, v, 0) || !Roadmap::isTaut(v, bend, next, 0))
          return false;
        const double in_x = v.x - previous.x, in_y = v.y - previous.y;
        const double turn = in_x * (next.y - v.y) - in_y * (next.x - v.x);
        const double obstacle_side = in_x * (-sy) - in_y * (-sx);
        return turn * obstacle_side >= 0.0;
      }
    }
    return false;
  }

  std::function<bool(const Point2D&, const Point2D&, const Point2D&)> tightCheck() const
  {
    return [this](const Point2D& a, const Point2D& v, const Point2D& b)
    { return isTightCorner(a, v, b); };
  }

  void addConnected(const Point2D& p, NodeKind kind, int candidate_factor = 1, int bend = 0)
  {
    addNode(kind, p, roadmap.visibleEdges(p, connectionRule(candidate_factor), motionCheck(), bend),
            bend);
  }

  void addNode(NodeKind kind, const Point2D& p, const std::vector<Roadmap::Edge>& edges,
               int bend = 0)
  {
    roadmap.addNode(p, edges, bend);
    node_kinds.push_back(kind);
  }

  /// The convex corners of the grown obstacles: where a cell corner has exactly one obstacle
  /// cell among its four, a node on the bisector just beyond the required clearance. Shortest
  /// paths bend there; with them the roadmap holds a visibility graph of the map.
  void addCornerNodes()
  {
    const int width = inflated.width(), height = inflated.height();
    const auto blocked = [&](int c, int r) {
      return inflated.contains({c, r}) && inflated.at({c, r}) == kOccupiedCell;
    };
    const auto open = [&](int c, int r) {
      return inflated.contains({c, r}) && inflated.at({c, r}) != kOccupiedCell;
    };
    const double offset = (robot_radius_cells + cornerNodeOffset()) / std::sqrt(2.0);
    for (int row = 0; row <= height; ++row)
    {
      for (int col = 0; col <= width; ++col)
      {
        // The four cells around corner (col, row): lower-left, lower-right, upper-left,
        // upper-right.
        const int cs[4] = {col - 1, col, col - 1, col};
        const int rs[4] = {row - 1, row - 1, row, row};
        int obstacles = 0, opens = 0, which = -1;
        for (int k = 0; k < 4; ++k)
        {
          if (blocked(cs[k], rs[k]))
          {
            ++obstacles;
            which = k;
          }
          else if (open(cs[k], rs[k]))
            ++opens;
        }
        if (obstacles != 1 || opens != 3)
          continue;
        const double dx = (which % 2 == 0) ? 1.0 : -1.0;  // away from the obstacle cell
        const double dy = (which < 2) ? 1.0 : -1.0;
        const Point2D p{col + dx * offset, row + dy * offset};
        if (isFree(p))
        {
          corner_nodes.push_back(p);
          corner_bends.push_back(dx * dy > 0.0 ? 1 : -1);
        }
      }
    }
    // Cluttered maps (random obstacles) have a convex corner at nearly every obstacle cell: past
    // the budget, keep one corner per square block, the smallest blocks that fit it. The
    // shortcut pulls the path around the corners left out.
    const std::size_t budget =
        std::max<std::size_t>(kMinCornerBudget, free_cells.size() / kFreeCellsPerCorner);
    for (double block : {2.0, 3.0, 4.0, 6.0, 8.0, 12.0, 16.0, 24.0, 32.0})
    {
      if (corner_nodes.size() <= budget)
        break;
      std::vector<std::uint8_t> taken(
          static_cast<std::size_t>(std::ceil((width + 1) / block) + 1) *
              static_cast<std::size_t>(std::ceil((height + 1) / block) + 1),
          0);
      const int blocks_per_row = static_cast<int>(std::ceil((width + 1) / block)) + 1;
      std::vector<Point2D> kept;
      std::vector<int> kept_bends;
      for (std::size_t i = 0; i < corner_nodes.size(); ++i)
      {
        const Point2D& p = corner_nodes[i];
        const int bucket =
            static_cast<int>(p.y / block) * blocks_per_row + static_cast<int>(p.x / block);
        if (!taken[bucket])
        {
          taken[bucket] = 1;
          kept.push_back(p);
          kept_bends.push_back(corner_bends[i]);
        }
      }
      corner_nodes = std::move(kept);
      corner_bends = std::move(kept_bends);
    }
  }

  /// Nodes at the bottlenecks of the free space: saddle cells of the distance transform (doors,
  /// the narrowest spot of a corridor), the narrowest first and one per block, where no corner
  /// node already leads through the gap.
  void addBottleneckNodes()
  {
    const int width = inflated.width();
    std::vector<std::pair<double, int>> candidates;
    const auto value = [&](int c, int r)
    { return isGridCell(c, r) ? field.centreClearance(c, r) : -1.0; };
    for (int index : ridge_cells)
    {
      const int col = index % width, row = index / width;
      const double here = field.centreClearance(col, row);
      if (here > robot_radius_cells + kNarrowClearance)
        continue;
      // A saddle of the distance transform: a maximum across one axis, a minimum along the
      // perpendicular one, both neighbours there on the grid (a passage, not a dead end).
      bool saddle = false;
      for (int k = 0; k < 4 && !saddle; ++k)
      {
        const int p = (k + 2) % 4;
        saddle = here >= value(col + kMoveCol[k], row + kMoveRow[k]) &&
                 here >= value(col - kMoveCol[k], row - kMoveRow[k]) &&
                 here <= value(col + kMoveCol[p], row + kMoveRow[p]) &&
                 here <= value(col - kMoveCol[p], row - kMoveRow[p]);
      }
      if (saddle)
        candidates.push_back({here, index});
    }
    // The narrowest first, then one per block around it; none where a corner node is near (in a
    // gap between two obstacles their corners already lead through).
    std::sort(candidates.begin(), candidates.end());

    std::vector<std::uint8_t> has_corner(inflated.data().size(), 0);
    for (const Point2D& p : corner_nodes)
    {
      const int c = std::clamp(static_cast<int>(p.x), 0, width - 1);
      const int r = std::clamp(static_cast<int>(p.y), 0, inflated.height() - 1);
      has_corner[cellIndex(c, r)] = 1;
    }
    const auto corner_near = [&](int col, int row)
    {
      // A corner node as close as the gap's own clearance beyond the required one: the gap is
      // between corners whose nodes lead through it.
      const double near = std::max(0.0, field.centreClearance(col, row) - robot_radius_cells) +
                          kBottleneckCornerDistance;
      const int near_cells = static_cast<int>(std::ceil(near));
      for (int r = std::max(0, row - near_cells);
           r <= std::min(inflated.height() - 1, row + near_cells); ++r)
        for (int c = std::max(0, col - near_cells); c <= std::min(width - 1, col + near_cells); ++c)
          if (has_corner[cellIndex(c, r)] && std::hypot(c - col, r - row) <= near)
            return true;
      return false;
    };
    const double block = std::max(kBottleneckSpacing, 0.5 * robot_radius_cells);
    const int blocks_per_row = static_cast<int>(std::ceil(width / block)) + 1;
    std::vector<std::uint8_t> taken(
        static_cast<std::size_t>(blocks_per_row) *
            (static_cast<std::size_t>(std::ceil(inflated.height() / block)) + 1),
        0);
    for (const auto& candidate : candidates)
    {
      const int col = candidate.second % width, row = candidate.second / width;
      const int bucket =
          static_cast<int>(row / block) * blocks_per_row + static_cast<int>(col / block);
      if (!taken[bucket] && !corner_near(col, row))
      {
        taken[bucket] = 1;
        bottleneck_nodes.push_back(centre(col, row));
      }
    }
  }

  void growTo(int sample_count)
  {
    if (!structure_added)
    {
      structure_added = true;
      addCornerNodes();
      addBottleneckNodes();
      for (std::size_t i = 0; i < corner_nodes.size(); ++i)
        addConnected(corner_nodes[i], NodeKind::kCorner, kSampleCandidateFactor, cornerBend(i));
      for (const Point2D& p : bottleneck_nodes)
        addConnected(p, NodeKind::kBottleneck, kSampleCandidateFactor);
    }
    if (free_cells.empty() || samples >= sample_count)
      return;
    addSamples(sample_count - samples, free_cells, ridge_cells, narrow_cells);
    roadmap.placeLandmarks();
    nodes_at_landmarks = roadmap.size();
  }

  /// Samples `count` nodes, each a narrow, medial or uniform one by the shares of a build, from
  /// the given cells (all the map's, or those of a map update's affected region), and connects
  /// them.
  void addSamples(int count, const std::vector<int>& free, const std::vector<int>& ridge,
                  const std::vector<int>& narrow)
  {
    for (int i = 0; i < count; ++i)
    {
      Point2D p;
      const double kind = rng.uniform01();
      const std::vector<int>* cells = &free;
      if (kind < kNarrowShare && !narrow.empty())
        cells = &narrow;
      else if (kind < kNarrowShare + kMedialShare && !ridge.empty())
        cells = &ridge;
      if (samplePointIn(*cells, p))
        addConnected(p, NodeKind::kSample, kSampleCandidateFactor);
      ++samples;
    }
  }

  /// The roadmap path from `from` to `to`, both joined to the roadmap for this query only.
  bool searchRoadmap(const Point2D& from, const Point2D& to, std::vector<Point2D>& path) const
  {
    const ConnectionRule rule = connectionRule(kQueryCandidateFactor);
    const SegmentCheck is_free = motionCheck();
    return roadmap.shortestPath(from, roadmap.visibleEdges(from, rule, is_free), to,
                                roadmap.visibleEdges(to, rule, is_free), path);
  }

  /// The grid path between the cells of two points of one grid component, from `from` to `to`,
  /// pulled taut (the pulled path's segments are admissible).
  bool pulledGridPath(const Point2D& from, int from_cell, const Point2D& to, int to_cell,
                      std::vector<Point2D>& path) const
  {
    std::vector<Point2D> cells;
    if (!gridPath(from_cell, to_cell, cells))
      return false;
    cells.insert(cells.begin(), from);
    cells.push_back(to);
    const SegmentCheck is_free = motionCheck();
    path = shortcutPath(extendWhileVisible(cells, is_free), is_free);
    return true;
  }

  /// Keeps the inner points of a path whose segments are admissible as roadmap nodes, each
  /// joined to the previous one and to its neighbours (repairs the roadmap where it lacked
  /// that path).
  void keepAsNodes(const std::vector<Point2D>& path)
  {
    const SegmentCheck is_free = motionCheck();
    int previous = -1;
    for (std::size_t i = 1; i + 1 < path.size(); ++i)
    {
      std::vector<Roadmap::Edge> edges = roadmap.visibleEdges(path[i], connectionRule(1), is_free);
      if (previous >= 0 && std::none_of(edges.begin(), edges.end(),
                                        [&](const Roadmap::Edge& e) { return e.to == previous; }))
        edges.push_back({previous, distance(path[i], path[i - 1])});
      addNode(NodeKind::kRepair, path[i], edges);
      previous = static_cast<int>(roadmap.size()) - 1;
    }
    if (roadmap.size() > kLandmarkRefresh * nodes_at_landmarks)
    {
      roadmap.placeLandmarks();
      nodes_at_landmarks = roadmap.size();
    }
  }

  /// Repairs the roadmap where it lacks the path between two points of one grid component: the
  /// pulled grid path becomes roadmap nodes (kept for later queries) and is the result.
  bool repairRoadmap(const Point2D& from, int from_cell, const Point2D& to, int to_cell,
                     std::vector<Point2D>& path)
  {
    if (!pulledGridPath(from, from_cell, to, to_cell, path))
      return false;
    keepAsNodes(path);
    return true;
  }

  /// The nearest admissible point within max_distance [cells] of p, reached from p by a
  /// straight segment that crosses no obstacle cell when `through_free_cells` (a start leaving
  /// the inflated zone); false when there is none.
  bool nearestAdmissible(const Point2D& p, double max_distance, bool through_free_cells,
                         Point2D& result) const
  {
    const auto is_not_obstacle = [](std::int8_t value) { return value != kOccupiedCell; };
    for (double r = kSearchStep; r <= max_distance + 1e-12; r += kSearchStep)
    {
      double best = std::numeric_limits<double>::infinity();
      for (int k = 0; k < kSearchDirections; ++k)
      {
        const double angle = 2.0 * M_PI * k / kSearchDirections;
        const Point2D q{p.x + r * std::cos(angle), p.y + r * std::sin(angle)};
        const double c = field.clearance(q.x, q.y);
        if (c > robot_radius_cells + 2.0 * ClearanceField::kSlack && -c < best &&
            (!through_free_cells ||
             isSegmentAllowed(inflated, p.x, p.y, q.x, q.y, is_not_obstacle)))
        {
          best = -c;  // the most clearance at this distance
          result = q;
        }
      }
      if (std::isfinite(best))
        return true;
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
    if (inflated.at(cell) == kOccupiedCell)
      return what + " " + formatPoint(pose) + " is in an obstacle";
    if (!may_be_in_zone && !isFree(grid_point))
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
      left_inflated_zone =
          nearestAdmissible(start_grid, robot_radius_cells + kExitSearchMargin, true, from);
      if (!left_inflated_zone)
        problem = "start " + formatPoint(start) +
                  " is within the inflation (robot_radius + safety margin) of obstacles with no "
                  "straight way out";
    }
    return problem;
  }

  /// The straight segment when it is free, else the roadmap path; a pair the grid connects
  /// repairs the roadmap when it has no path, other pairs double it (up to max_samples).
  bool searchGrowingRoadmap(const Point2D& from, int from_cell, const Point2D& to, int to_cell,
                            std::vector<Point2D>& path, int& growths)
  {
    if (isMotionFree(from, to))
    {
      path = {from, to};
      return true;
    }
    if (searchRoadmap(from, to, path))
      return true;
    if (from_cell >= 0 && to_cell >= 0 && component[from_cell] == component[to_cell])
      return repairRoadmap(from, from_cell, to, to_cell, path);
    while (!searchRoadmap(from, to, path))
    {
      if (samples >= params.max_samples || free_cells.empty())
        return false;
      growTo(std::min(2 * std::max(samples, 1), params.max_samples));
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

  // --- following a changed map -------------------------------------------------------------
  /// Where the previous map's grid lies in this one: its cell (c, r) is this one's
  /// (c + offset.col, r + offset.row). False unless the two have the same resolution and yaw,
  /// their origins differ by whole cells, and the old grid fits inside this one.
  bool offsetOf(const OccupancyGrid& old_map, CellIndex& offset) const
  {
    const double res = inflated.resolution();
    if (std::abs(old_map.resolution() - res) > kGridAlignment * res ||
        std::abs(wrapAngle(old_map.origin().theta - inflated.origin().theta)) > kGridAlignment)
      return false;
    const Point2D o = toGrid(old_map.origin().x, old_map.origin().y);
    const double col = std::round(o.x), row = std::round(o.y);
    if (!(std::abs(o.x - col) <= kGridAlignment && std::abs(o.y - row) <= kGridAlignment))
      return false;
    offset = {static_cast<int>(col), static_cast<int>(row)};
    return offset.col >= 0 && offset.row >= 0 && offset.col + old_map.width() <= inflated.width() &&
           offset.row + old_map.height() <= inflated.height();
  }

  MapChange changeFrom(const Impl& old, const CellIndex& offset) const
  {
    const int width = inflated.width(), height = inflated.height();
    const std::size_t cells = static_cast<std::size_t>(width) * height;
    std::vector<bool> changed(cells, false), blocked(cells, false);
    MapChange change;
    for (int row = 0; row < height; ++row)
    {
      for (int col = 0; col < width; ++col)
      {
        // Off the old map counts as obstacle there, as its clearance field had it.
        const bool was = old.field.isObstacle(col - offset.col, row - offset.row);
        const bool is = field.isObstacle(col, row);
        if (was == is)
          continue;
        const std::size_t index = static_cast<std::size_t>(row) * width + col;
        changed[index] = true;
        blocked[index] = is;
        ++change.changed_cells;
        change.freed_cells += !is;
      }
    }
    // Few changed cells (most updates): their distances within reach from a square around
    // each; many: the distance transforms of the whole grid (22 ms of a 40 ms update on a
    // partly revealed willow at 0.05 m, for 15 changed cells).
    const int node_horizon = static_cast<int>(std::ceil(robot_radius_cells + kNodeReach)) + 1;
    const int edge_horizon = static_cast<int>(std::ceil(robot_radius_cells + kEdgeReach)) + 1;
    const std::size_t square =
        static_cast<std::size_t>(2 * node_horizon + 1) * (2 * node_horizon + 1);
    if (change.changed_cells * square < cells)
    {
      change.to_changed.assign(cells, kInfinity);
      change.to_blocked.assign(cells, kInfinity);
      change.blocked_horizon = edge_horizon;
      for (std::size_t index = 0; index < cells; ++index)
      {
        if (!changed[index])
          continue;
        const int col = static_cast<int>(index % width), row = static_cast<int>(index / width);
        markWithin(change.to_changed, col, row, node_horizon);
        if (blocked[index])
          markWithin(change.to_blocked, col, row, edge_horizon);
      }
    }
    else
    {
      change.to_changed = squaredDistanceTransform(changed, width, height);
      change.to_blocked = squaredDistanceTransform(blocked, width, height);
    }
    return change;
  }

  /// Lowers the squared distances [cells^2] within `horizon` cells of (col, row) to it.
  void markWithin(std::vector<double>& squared, int col, int row, int horizon) const
  {
    const int width = inflated.width(), height = inflated.height();
    for (int r = std::max(0, row - horizon); r <= std::min(height - 1, row + horizon); ++r)
      for (int c = std::max(0, col - horizon); c <= std::min(width - 1, col + horizon); ++c)
      {
        const double d = static_cast<double>((c - col) * (c - col) + (r - row) * (r - row));
        double& value = squared[static_cast<std::size_t>(r) * width + c];
        value = std::min(value, d);
      }
  }

  std::size_t cellOf(const Point2D& p) const
  {
    const int col = std::clamp(static_cast<int>(std::floor(p.x)), 0, inflated.width() - 1);
    const int row = std::clamp(static_cast<int>(std::floor(p.y)), 0, inflated.height() - 1);
    return static_cast<std::size_t>(cellIndex(col, row));
  }

  /// True when a node at p is placed again after the change.
  bool inAffectedRegion(const Point2D& p, const MapChange& change) const
  {
    const double reach = robot_radius_cells + kNodeReach;
    return change.to_changed[cellOf(p)] <= reach * reach;
  }

  /// True when the segment passes a cell whose centre is within the edge reach of a cell that
  /// became an obstacle (the only change that can make an admissible segment inadmissible).
  bool passesNearBlocked(const Point2D& a, const Point2D& b, const MapChange& change) const
  {
    const double reach = robot_radius_cells + kEdgeReach;
    // The centres of the segment's cells lie within its length + a cell diagonal of the centre
    // of a's cell: far enough from every new obstacle there, the walk is not needed.
    const double at_a = std::min(std::sqrt(change.to_blocked[cellOf(a)]), change.blocked_horizon);
    if (at_a - distance(a, b) - std::sqrt(2.0) > reach)
      return false;
    return !visitSupercoverCells(a.x, a.y, b.x, b.y,
                                 [&](const CellIndex& cell)
                                 {
                                   return inflated.contains(cell) &&
                                          change.to_blocked[cellIndex(cell.col, cell.row)] >
                                              reach * reach;
                                 });
  }

  /// The cells of the list within the affected region.
  std::vector<int> affectedCells(const std::vector<int>& cells, const MapChange& change) const
  {
    std::vector<int> affected;
    for (int index : cells)
      if (inAffectedRegion(centre(index % inflated.width(), index / inflated.width()), change))
        affected.push_back(index);
    return affected;
  }

  /// The roadmap of the previous map, shifted by offset, without what the change can affect;
  /// the affected region placed again as a build would (its corner and bottleneck nodes, its
  /// share of num_samples); the kept nodes that lost an edge connected again.
  void followRoadmap(const Impl& old, const CellIndex& offset, const MapChange& change,
                     const std::vector<int>& affected_free, MapUpdateStats& stats)
  {
    const std::vector<Point2D>& old_nodes = old.roadmap.nodes();
    const auto& old_adjacency = old.roadmap.adjacency();
    std::vector<int> new_id(old_nodes.size(), -1);
    std::vector<int> kept;  // old ids, in order
    for (std::size_t i = 0; i < old_nodes.size(); ++i)
    {
      const Point2D p{old_nodes[i].x + offset.col, old_nodes[i].y + offset.row};
      if (inAffectedRegion(p, change))
        continue;
      std::vector<Roadmap::Edge> edges;  // to kept nodes before it; later ones add theirs
      for (const Roadmap::Edge& edge : old_adjacency[i])
        if (edge.to < static_cast<int>(i) && new_id[edge.to] >= 0 &&
            !passesNearBlocked(p, roadmap.nodes()[new_id[edge.to]], change))
          edges.push_back({new_id[edge.to], edge.length});
      new_id[i] = static_cast<int>(roadmap.size());
      kept.push_back(static_cast<int>(i));
      addNode(old.node_kinds[i], p, edges, old.roadmap.bend(static_cast<int>(i)));
      if (old.node_kinds[i] == NodeKind::kSample)
        ++samples;
    }
    // The kept nodes that lost an edge (to a removed node, or one near a new obstacle), before
    // the new nodes add theirs.
    std::vector<int> lost_edges;
    for (std::size_t k = 0; k < kept.size(); ++k)
      if (roadmap.adjacency()[k].size() < old_adjacency[kept[k]].size())
        lost_edges.push_back(static_cast<int>(k));
    stats.kept_nodes = roadmap.size();
    stats.removed_nodes = old_nodes.size() - kept.size();
    stats.kept_edges = roadmap.edgeCount();
    stats.removed_edges = old.roadmap.edgeCount() - roadmap.edgeCount();

    structure_added = true;
    addCornerNodes();
    addBottleneckNodes();
    for (std::size_t i = 0; i < corner_nodes.size(); ++i)
      if (inAffectedRegion(corner_nodes[i], change))
        addConnected(corner_nodes[i], NodeKind::kCorner, kSampleCandidateFactor, cornerBend(i));
    for (const Point2D& p : bottleneck_nodes)
      if (inAffectedRegion(p, change))
        addConnected(p, NodeKind::kBottleneck, kSampleCandidateFactor);
    // A build's density: num_samples over the free cells (rounded at random, so that many
    // small changes sample as much as one large one on average).
    const double wanted = static_cast<double>(params.num_samples) * affected_free.size() /
                          std::max<std::size_t>(1, free_cells.size());
    const int count = static_cast<int>(std::floor(wanted + rng.uniform01()));
    addSamples(count, affected_free, affectedCells(ridge_cells, change),
               affectedCells(narrow_cells, change));

    const ConnectionRule rule = connectionRule(kSampleCandidateFactor);
    const SegmentCheck is_free = motionCheck();
    for (int id : lost_edges)
      for (const Roadmap::Edge& edge :
           roadmap.visibleEdges(roadmap.nodes()[id], rule, is_free, roadmap.bend(id)))
        if (roadmap.addEdge(id, edge.to, edge.length))
          ++stats.reconnected_edges;
    stats.added_nodes = roadmap.size() - stats.kept_nodes;
    roadmap.placeLandmarks();
    nodes_at_landmarks = roadmap.size();
    keepGridLandmarks(old, offset, change);
  }

  /// The previous map's grid landmarks, shifted, when the change only added obstacles: grid
  /// distances then only grow, so |d(L, a) - d(L, b)| <= d_old(a, b) <= d_new(a, b) still bounds
  /// them from below. A freed cell may shorten them: the landmarks are placed again on use.
  void keepGridLandmarks(const Impl& old, const CellIndex& offset, const MapChange& change)
  {
    if (!old.grid_landmarks_placed || change.freed_cells > 0)
      return;
    const int width = inflated.width(), old_width = old.inflated.width();
    grid_landmarks.clear();
    for (const std::vector<float>& old_distances : old.grid_landmarks)
    {
      std::vector<float> distances(inflated.data().size(), std::numeric_limits<float>::infinity());
      for (int row = 0; row < old.inflated.height(); ++row)
        std::copy_n(
            old_distances.begin() + static_cast<std::ptrdiff_t>(row) * old_width, old_width,
            distances.begin() + static_cast<std::ptrdiff_t>(row + offset.row) * width + offset.col);
      grid_landmarks.push_back(std::move(distances));
    }
    grid_landmarks_placed = true;
  }

  InflationParams inflation;
  ClearanceField field;
  const OccupancyGrid& inflated;  ///< field's configuration grid
  PrmParams params;
  double robot_radius_cells;   ///< The required clearance [cells]
  double merge_spacing_cells;  ///< Waypoints closer than this merge [cells]
  double connection_radius_cells;
  double origin_cos, origin_sin;  ///< Of the map's yaw, once (toWorld runs per waypoint)
  ompl::RNG rng;
  ob::SpaceInformationPtr si;
  ob::State* scratch_from = nullptr;
  ob::State* scratch_to = nullptr;
  std::vector<int> free_cells;      ///< Grid cells (admissible centre), for sampling
  std::vector<int> ridge_cells;     ///< Grid cells on the medial axis
  std::vector<int> narrow_cells;    ///< Ridge cells of narrow passages
  std::vector<std::uint8_t> moves;  ///< Per cell: admissible moves (bits, kMoveCol order)
  /// Octile distances from grid landmarks (placed on first use)
  mutable std::vector<std::vector<float>> grid_landmarks;
  mutable bool grid_landmarks_placed = false;
  /// gridPath's per-cell state, kept between searches: two arrays of the map's size allocated
  /// and filled per detour check cost more than the search on large maps. Costs are infinite
  /// except at the cells the last search reached, which the next one resets first.
  struct GridSearch
  {
    using Entry = std::pair<double, int>;  ///< cost + heuristic, cell
    std::vector<double> cost;
    std::vector<int> parent;  ///< Valid where the cost is finite
    std::vector<int> reached;
    std::vector<Entry> open;  ///< a binary heap (std::push_heap, std::greater)

    void begin(std::size_t cells)
    {
      if (cost.size() != cells)
      {
        cost.assign(cells, kInfinity);
        parent.resize(cells);
      }
      else
      {
        for (int cell : reached)
          cost[cell] = kInfinity;
      }
      reached.clear();
      open.clear();
    }
    void reach(int cell, double cell_cost, int from)
    {
      if (cost[cell] == kInfinity)
        reached.push_back(cell);
      cost[cell] = cell_cost;
      parent[cell] = from;
    }
  };
  mutable GridSearch grid_search;
  std::vector<int> component;             ///< Per cell: connected component, -1 off the grid
  std::vector<Point2D> corner_nodes;      ///< Roadmap nodes at convex corners
  std::vector<int> corner_bends;          ///< Their Roadmap::addNode bends
  std::vector<Point2D> bottleneck_nodes;  ///< Roadmap nodes at bottlenecks of the medial axis
  bool structure_added = false;           ///< Corner nodes are in the roadmap
  int samples = 0;                        ///< Sampled roadmap nodes (uniform and medial)
  std::vector<NodeKind> node_kinds;       ///< Per roadmap node
  std::size_t nodes_at_landmarks = 0;     ///< Roadmap size when the landmarks were placed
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
  impl_->labelComponents();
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

MapUpdateStats PrmPlanner::updateMap(const OccupancyGrid& map,
                                     const std::function<void(const OccupancyGrid&)>& on_inflated)
{
  MapUpdateStats stats;
  const double begin = threadCpuSeconds();
  auto next = std::make_unique<Impl>(map, impl_->inflation, impl_->params);
  const double callback_begin = threadCpuSeconds();
  if (on_inflated)
    on_inflated(next->inflated);
  const double callback_seconds = threadCpuSeconds() - callback_begin;
  CellIndex offset;
  Impl::MapChange change;
  if (!impl_->structure_added)
    stats.rebuild_reason = "no roadmap was built on the previous map";
  else if (!next->offsetOf(impl_->inflated, offset))
    stats.rebuild_reason =
        "the map does not contain the previous one at a whole-cell offset (resolution, yaw, "
        "origin or a smaller size)";
  else
    change = next->changeFrom(*impl_, offset);
  if (stats.rebuild_reason.empty())
    next->labelComponents(impl_.get(), offset, &change);
  else
    next->labelComponents();
  stats.free_cells = next->free_cells.size();
  stats.changed_cells = change.changed_cells;
  const double roadmap_begin = threadCpuSeconds();
  stats.map_seconds = roadmap_begin - begin - callback_seconds;
  if (stats.rebuild_reason.empty())
  {
    const std::vector<int> affected_free = next->affectedCells(next->free_cells, change);
    stats.affected_cells = affected_free.size();
    if (stats.affected_cells > kMaxAffectedShare * stats.free_cells)
    {
      stats.rebuild_reason = "the change reaches " + std::to_string(stats.affected_cells) +
                             " of the " + std::to_string(stats.free_cells) + " free cells";
    }
    else
    {
      next->rng = impl_->rng;  // the sequence of samples goes on
      next->followRoadmap(*impl_, offset, change, affected_free, stats);
    }
  }
  if (!stats.rebuild_reason.empty())
  {
    stats.rebuilt = true;
    next->growTo(next->params.num_samples);
    stats.added_nodes = next->roadmap.size();
  }
  stats.roadmap_seconds = threadCpuSeconds() - roadmap_begin;
  impl_ = std::move(next);
  return stats;
}

std::size_t PrmPlanner::cornerNodeCount() const
{
  return impl_->corner_nodes.size() + impl_->bottleneck_nodes.size();
}

bool PrmPlanner::isAdmissible(const Point2D& point) const
{
  return impl_->isFree(impl_->toGrid(point.x, point.y));
}

double PrmPlanner::clearance(const Point2D& point) const
{
  const Point2D p = impl_->toGrid(point.x, point.y);
  return impl_->field.clearance(p.x, p.y) * impl_->inflated.resolution();
}

bool PrmPlanner::areConnected(const Point2D& a, const Point2D& b) const
{
  const int from = impl_->anchorCell(impl_->toGrid(a.x, a.y));
  const int to = impl_->anchorCell(impl_->toGrid(b.x, b.y));
  return from >= 0 && to >= 0 && impl_->component[from] == impl_->component[to];
}

PlanResult PrmPlanner::plan(const Pose2D& start, const Pose2D& goal, double goal_tolerance)
{
  Impl& impl = *impl_;
  PlanResult result;
  const Point2D start_grid = impl.toGrid(start.x, start.y);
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
  Point2D goal_grid = impl.toGrid(goal.x, goal.y);
  Pose2D planned_goal = goal;
  if (goal_tolerance > 0.0 && std::isfinite(goal_tolerance) && std::isfinite(goal_grid.x) &&
      std::isfinite(goal_grid.y) && !impl.isFree(goal_grid))
  {
    // As move_base: the nearest admissible point within the tolerance stands in for the goal.
    Point2D replaced;
    if (!impl.nearestAdmissible(goal_grid, goal_tolerance / impl.inflated.resolution(), false,
                                replaced))
    {
      result.failure_reason = "goal " + formatPoint(goal) +
                              " has no admissible point (outside robot_radius + safety margin "
                              "of every obstacle) within the tolerance of " +
                              std::to_string(goal_tolerance) + " m";
      return result;
    }
    goal_grid = replaced;
    planned_goal = impl.toWorld(replaced, goal.theta);
    result.goal_replaced = true;
  }
  Point2D from = start_grid;  // where the roadmap part begins
  result.failure_reason = impl.queryProblem(start, start_grid, planned_goal, goal_grid, from,
                                            result.left_inflated_zone);
  if (!result.failure_reason.empty())
    return result;

  // The grid's components answer an unconnected pair at once.
  const int from_cell = impl.anchorCell(from);
  const int to_cell = impl.anchorCell(goal_grid);
  if (from_cell >= 0 && to_cell >= 0 && impl.component[from_cell] != impl.component[to_cell])
  {
    result.failure_reason = "no path: start and goal are not connected (start " +
                            formatPoint(start) + ", goal " + formatPoint(planned_goal) + ")";
    return result;
  }

  buildRoadmap();
  std::vector<Point2D> path;
  const bool found =
      impl.searchGrowingRoadmap(from, from_cell, goal_grid, to_cell, path, result.roadmap_growths);
  result.roadmap_nodes = impl.roadmap.size();
  result.roadmap_edges = impl.roadmap.edgeCount();
  if (!found)
  {
    result.failure_reason =
        "no path from " + formatPoint(start) + " to " + formatPoint(planned_goal) +
        " on a roadmap of max_samples = " + std::to_string(impl.params.max_samples) + " nodes";
    return result;
  }
  if (impl.params.simplify_path)
  {
    const SegmentCheck is_free = impl.motionCheck();
    path = mergeCloseVertices(simplifyPath(path, is_free, impl.params.max_simplify_rounds,
                                           kSimplifyTolerance, impl.tightCheck()),
                              impl.merge_spacing_cells, is_free);
  }
  if (impl.params.simplify_path && from_cell >= 0 && to_cell >= 0 &&
      polylineLength(path) > kDetourCheckRatio * distance(from, goal_grid) &&
      polylineLength(path) > kDetourOverGridBound * impl.gridDistanceLowerBound(from_cell, to_cell))
  {
    std::vector<Point2D> grid_path;
    if (impl.pulledGridPath(from, from_cell, goal_grid, to_cell, grid_path))
    {
      const SegmentCheck is_free = impl.motionCheck();
      std::vector<Point2D> simplified =
          mergeCloseVertices(simplifyPath(grid_path, is_free, impl.params.max_simplify_rounds,
                                          kSimplifyTolerance, impl.tightCheck()),
                             impl.merge_spacing_cells, is_free);
      if (polylineLength(simplified) < (1.0 - kDetourGain) * polylineLength(path))
      {
        impl.keepAsNodes(grid_path);
        path = std::move(simplified);
        result.roadmap_nodes = impl.roadmap.size();
        result.roadmap_edges = impl.roadmap.edgeCount();
      }
      else if (polylineLength(simplified) < polylineLength(path))
      {
        path = std::move(simplified);
      }
    }
  }
  if (result.left_inflated_zone)
    path.insert(path.begin(), start_grid);
  result.waypoints = impl.toWaypoints(path, start, planned_goal);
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
