#include "roadmap.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>

namespace diff_drive_nav
{
namespace
{
/// Landmarks of the ALT heuristic (A*, landmarks, triangle inequality): graph distances from a
/// few roadmap nodes, computed once per roadmap, bound the remaining path far more tightly than
/// the straight line on maps with walls, so a query expands a fraction of the roadmap. Eight,
/// not 16: the query's A* took fewer instructions with 8 on a 1-cell maze (14.6M against 17.9M
/// for 20 queries, callgrind) and on 30 % random obstacles (44.6M against 47.7M), where each
/// bound's cost outweighs its tightness; and the build runs half as many landmark Dijkstras.
constexpr int kLandmarkCount = 8;

/// Side of the nearest-neighbour buckets [cells].
constexpr double kBucket = 4.0;

constexpr double kInfinity = std::numeric_limits<double>::infinity();
}  // namespace

Roadmap::Roadmap(double width, double height)
    : bucket_cols_(std::max(1, static_cast<int>(std::ceil(width / kBucket)))),
      bucket_rows_(std::max(1, static_cast<int>(std::ceil(height / kBucket)))),
      buckets_(static_cast<std::size_t>(bucket_cols_) * bucket_rows_)
{
}

int Roadmap::bucketCol(double x) const
{
  return std::clamp(static_cast<int>(std::floor(x / kBucket)), 0, bucket_cols_ - 1);
}

int Roadmap::bucketRow(double y) const
{
  return std::clamp(static_cast<int>(std::floor(y / kBucket)), 0, bucket_rows_ - 1);
}

std::vector<int> Roadmap::connectionCandidates(const Point2D& p, const ConnectionRule& rule) const
{
  // Rings of buckets around p's bucket, until the k-th nearest seen is no farther than any node
  // of the next ring can be (nodes beyond the extent sit in border buckets, farther still).
  // Squared distances throughout (the order is the same; no square root per node seen, which
  // with the bucket scan was a quarter of a cluttered map's build), and a scratch buffer kept
  // per thread instead of one allocation per call.
  const std::size_t wanted =
      rule.max_neighbors > 0 ? static_cast<std::size_t>(rule.candidate_factor) * rule.max_neighbors
                             : nodes_.size();
  if (wanted == 0)
    return {};
  thread_local std::vector<std::pair<double, int>> seen;
  seen.clear();
  const int pc = bucketCol(p.x), pr = bucketRow(p.y);
  const int max_ring = std::max(bucket_cols_, bucket_rows_);
  const double radius_squared = rule.radius * rule.radius;
  std::size_t counted = 0;  // seen[0, counted) are no farther than the last ring's bound
  for (int ring = 0; ring <= max_ring; ++ring)
  {
    for (int r = pr - ring; r <= pr + ring; ++r)
    {
      if (r < 0 || r >= bucket_rows_)
        continue;
      const bool edge_row = r == pr - ring || r == pr + ring;
      for (int c = pc - ring; c <= pc + ring; c += edge_row ? 1 : 2 * ring)
      {
        if (c >= 0 && c < bucket_cols_)
          for (int id : buckets_[static_cast<std::size_t>(r) * bucket_cols_ + c])
          {
            const double dx = p.x - nodes_[id].x, dy = p.y - nodes_[id].y;
            seen.push_back({dx * dx + dy * dy, id});
          }
        if (ring == 0)
          break;
      }
    }
    // Unseen nodes lie in buckets of ring + 1 or beyond: no nearer than this to p.
    const double unseen = std::min({p.x - (pc - ring) * kBucket, (pc + ring + 1) * kBucket - p.x,
                                    p.y - (pr - ring) * kBucket, (pr + ring + 1) * kBucket - p.y});
    if (rule.radius > 0.0 && unseen > rule.radius)
      break;
    if (seen.size() >= wanted && unseen >= 0.0)
    {
      // Move the seen nodes within the bound to the front (the bound only grows, so those
      // already there stay).
      const double unseen_squared = unseen * unseen;
      counted = static_cast<std::size_t>(std::partition(seen.begin() + counted, seen.end(),
                                                        [&](const std::pair<double, int>& s)
                                                        { return s.first <= unseen_squared; }) -
                                         seen.begin());
      if (counted >= wanted)
        break;
    }
  }
  if (rule.radius > 0.0)
    seen.erase(
        std::remove_if(seen.begin(), seen.end(),
                       [&](const std::pair<double, int>& s) { return s.first > radius_squared; }),
        seen.end());
  // Only the wanted nearest are ordered (the rings hold several times more on dense maps).
  if (seen.size() > wanted)
  {
    std::nth_element(seen.begin(), seen.begin() + (wanted - 1), seen.end());
    seen.resize(wanted);
  }
  std::sort(seen.begin(), seen.end());
  std::vector<int> candidates;
  candidates.reserve(seen.size());
  for (const auto& s : seen)
    candidates.push_back(s.second);
  return candidates;
}

bool Roadmap::isTaut(const Point2D& a, int a_bend, const Point2D& b, int b_bend)
{
  const double slope_sign = (b.x - a.x) * (b.y - a.y);
  return slope_sign * a_bend <= 0.0 && slope_sign * b_bend <= 0.0;
}

std::vector<Roadmap::Edge> Roadmap::visibleEdges(const Point2D& p, const ConnectionRule& rule,
                                                 const SegmentCheck& is_free, int bend) const
{
  std::vector<Edge> edges;
  if (rule.max_neighbors > 0)
    edges.reserve(rule.max_neighbors);
  for (int candidate : connectionCandidates(p, rule))
  {
    const Point2D& q = nodes_[candidate];
    if (isTaut(p, bend, q, bend_[candidate]) && is_free(p, q))
      edges.push_back({candidate, distance(p, q)});
    if (rule.max_neighbors > 0 && static_cast<int>(edges.size()) >= rule.max_neighbors)
      break;
  }
  return edges;
}

void Roadmap::addNode(const Point2D& p, const std::vector<Edge>& edges, int bend)
{
  const int id = static_cast<int>(nodes_.size());
  nodes_.push_back(p);
  bend_.push_back(static_cast<signed char>(bend > 0 ? 1 : (bend < 0 ? -1 : 0)));
  adjacency_.emplace_back(edges);
  for (const Edge& edge : edges)
    adjacency_[edge.to].push_back({id, edge.length});
  edge_count_ += edges.size();
  buckets_[static_cast<std::size_t>(bucketRow(p.y)) * bucket_cols_ + bucketCol(p.x)].push_back(id);
  // Until placeLandmarks() runs again, the new node has no landmark bounds (the straight line
  // stands in).
  landmark_distance_.resize(landmark_distance_.size() + landmark_count_, kInfinity);
}

bool Roadmap::addEdge(int a, int b, double length)
{
  if (a == b || std::any_of(adjacency_[a].begin(), adjacency_[a].end(),
                            [b](const Edge& edge) { return edge.to == b; }))
    return false;
  adjacency_[a].push_back({b, length});
  adjacency_[b].push_back({a, length});
  ++edge_count_;
  return true;
}

namespace
{
/// The roadmap's edges in one contiguous array (compressed sparse rows) for the landmark
/// Dijkstras: the per-node adjacency vectors scattered over the heap made each relaxation a cache
/// miss, which was most of a large roadmap's build (random1024_10: 29 % of the CPU samples).
struct CompactGraph
{
  std::vector<int> first;  ///< [node]: index of its first edge; [n]: the edge count
  std::vector<int> to;
  std::vector<double> length;
};

CompactGraph compact(const std::vector<std::vector<Roadmap::Edge>>& adjacency)
{
  CompactGraph graph;
  graph.first.reserve(adjacency.size() + 1);
  std::size_t edges = 0;
  for (const auto& list : adjacency)
    edges += list.size();
  graph.to.reserve(edges);
  graph.length.reserve(edges);
  for (const auto& list : adjacency)
  {
    graph.first.push_back(static_cast<int>(graph.to.size()));
    for (const Roadmap::Edge& edge : list)
    {
      graph.to.push_back(edge.to);
      graph.length.push_back(edge.length);
    }
  }
  graph.first.push_back(static_cast<int>(graph.to.size()));
  return graph;
}

/// Dijkstra over the compact graph from source into distance_to (sized to the node count,
/// reset here); the same relaxations in the same order as over the adjacency lists.
void distancesFrom(const CompactGraph& graph, int source, std::vector<double>& distance_to,
                   std::vector<std::pair<double, int>>& heap)
{
  std::fill(distance_to.begin(), distance_to.end(), kInfinity);
  using Entry = std::pair<double, int>;
  const auto later = std::greater<Entry>();
  heap.clear();
  distance_to[source] = 0.0;
  heap.push_back({0.0, source});
  while (!heap.empty())
  {
    std::pop_heap(heap.begin(), heap.end(), later);
    const auto [d, id] = heap.back();
    heap.pop_back();
    if (d > distance_to[id])
      continue;
    for (int e = graph.first[id]; e < graph.first[id + 1]; ++e)
    {
      const int next = graph.to[e];
      const double next_distance = d + graph.length[e];
      if (next_distance < distance_to[next])
      {
        distance_to[next] = next_distance;
        heap.push_back({next_distance, next});
        std::push_heap(heap.begin(), heap.end(), later);
      }
    }
  }
}
}  // namespace

void Roadmap::placeLandmarks()
{
  // Farthest-point landmarks: each next one is the reachable node farthest (in roadmap
  // distance) from those chosen so far.
  const int n = static_cast<int>(nodes_.size());
  landmark_count_ = std::min(kLandmarkCount, n);
  landmark_distance_.assign(static_cast<std::size_t>(n) * landmark_count_, kInfinity);
  std::vector<double> to_nearest_landmark(n, kInfinity);
  const CompactGraph graph = compact(adjacency_);
  std::vector<double> distance_to(n);
  std::vector<std::pair<double, int>> heap;
  heap.reserve(n);
  int next = 0;
  for (int l = 0; l < landmark_count_; ++l)
  {
    distancesFrom(graph, next, distance_to, heap);
    double farthest = -1.0;
    for (int v = 0; v < n; ++v)
    {
      landmark_distance_[v * landmark_count_ + l] = distance_to[v];
      to_nearest_landmark[v] = std::min(to_nearest_landmark[v], distance_to[v]);
      if (std::isfinite(to_nearest_landmark[v]) && to_nearest_landmark[v] > farthest)
      {
        farthest = to_nearest_landmark[v];
        next = v;
      }
    }
  }
}

double Roadmap::remainingLowerBound(int node, const Point2D& goal,
                                    const std::vector<std::pair<int, double>>& goal_landmarks) const
{
  // The straight line, or the triangle inequality |d(L, v) - d(L, goal)| at any landmark L
  // that reaches both.
  double bound = distance(nodes_[node], goal);
  const double* from_landmarks =
      &landmark_distance_[static_cast<std::size_t>(node) * landmark_count_];
  for (const auto& [l, to_goal] : goal_landmarks)
    if (from_landmarks[l] < kInfinity)
      bound = std::max(bound, std::abs(from_landmarks[l] - to_goal));
  return bound;
}

bool Roadmap::shortestPath(const Point2D& from, const std::vector<Edge>& from_edges,
                           const Point2D& to, const std::vector<Edge>& to_edges,
                           std::vector<Point2D>& path) const
{
  if (from_edges.empty() || to_edges.empty())
    return false;
  const int n = static_cast<int>(nodes_.size());
  const int start_id = n, goal_id = n + 1;
  SearchState& state = search_;
  const std::size_t slots = static_cast<std::size_t>(n) + 2;
  if (state.stamp.size() != slots)
  {
    state.stamp.assign(slots, 0);
    state.cost.resize(slots);
    state.bound.resize(slots);
    state.goal_link.resize(slots);
    state.parent.resize(slots);
    state.query = 0;
  }
  if (++state.query == 0)  // the stamps wrapped around: every old one would look current
  {
    std::fill(state.stamp.begin(), state.stamp.end(), 0);
    state.query = 1;
  }
  // A node's entries as a fresh search would have them, the first time this query reaches it.
  const auto touch = [&](int id)
  {
    if (state.stamp[id] != state.query)
    {
      state.stamp[id] = state.query;
      state.cost[id] = kInfinity;
      state.bound[id] = -1.0;
      state.goal_link[id] = kInfinity;
      state.parent[id] = -1;
    }
  };
  for (const Edge& edge : to_edges)  // edge length node -> goal
  {
    touch(edge.to);
    state.goal_link[edge.to] = edge.length;
  }
  // The goal's landmark distances through its edges: the heuristic stays consistent. Only the
  // landmarks that reach the goal bound anything; the others are left out of the bound's loop.
  std::vector<std::pair<int, double>> goal_landmarks;
  for (int l = 0; l < landmark_count_; ++l)
  {
    double to_goal = kInfinity;
    for (const Edge& edge : to_edges)
      to_goal = std::min(to_goal, landmark_distance_[edge.to * landmark_count_ + l] + edge.length);
    if (to_goal < kInfinity)
      goal_landmarks.push_back({l, to_goal});
  }

  auto point = [&](int id) { return id == start_id ? from : (id == goal_id ? to : nodes_[id]); };
  // Each node's bound once per query: on dense roadmaps a node is reached over many edges
  // before it is expanded, and the bound (every landmark) is most of a relaxation's cost.
  auto heuristic = [&](int id)
  {
    if (id >= n)  // the start (straight line) or the goal itself
      return id == goal_id ? 0.0 : distance(from, to);
    if (state.bound[id] < 0.0)
      state.bound[id] = remainingLowerBound(id, to, goal_landmarks);
    return state.bound[id];
  };
  using Open = SearchState::Open;
  const auto later = std::greater<Open>();
  std::vector<Open>& open = state.open;
  open.clear();
  auto relax = [&](int from_id, int to_id, double length)
  {
    touch(to_id);
    if (state.cost[from_id] + length < state.cost[to_id])
    {
      state.cost[to_id] = state.cost[from_id] + length;
      state.parent[to_id] = from_id;
      open.push_back({state.cost[to_id] + heuristic(to_id), to_id});
      std::push_heap(open.begin(), open.end(), later);
    }
  };
  touch(start_id);
  touch(goal_id);
  state.cost[start_id] = 0.0;
  for (const Edge& edge : from_edges)
    relax(start_id, edge.to, edge.length);
  while (!open.empty())
  {
    std::pop_heap(open.begin(), open.end(), later);
    const Open entry = open.back();
    open.pop_back();
    if (entry.id == goal_id)
      break;
    // A stale entry. Rounding may let one through whose node's cost fell by less than its
    // priority's last digit: expanded again at the current cost, it improves nothing.
    if (entry.priority > state.cost[entry.id] + heuristic(entry.id))
      continue;
    for (const Edge& edge : adjacency_[entry.id])
      relax(entry.id, edge.to, edge.length);
    if (std::isfinite(state.goal_link[entry.id]))
      relax(entry.id, goal_id, state.goal_link[entry.id]);
  }
  if (state.parent[goal_id] < 0)
    return false;
  path.clear();
  for (int id = goal_id; id >= 0; id = state.parent[id])
    path.push_back(point(id));
  std::reverse(path.begin(), path.end());
  return true;
}

}  // namespace diff_drive_nav
