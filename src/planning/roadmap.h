/// \file
/// The roadmap graph of the PRM (internal to the planning library): nodes, undirected edges
/// weighted by length, a bucket grid for the nearest nodes (exact k nearest; OMPL's GNAT with its
/// std::function distance was most of the build on cluttered maps), and A* with landmark (ALT)
/// lower bounds. It knows nothing of the map: collision checks come in as a SegmentCheck.
/// Coordinates are grid coordinates [cells].
#pragma once

#include <cmath>
#include <utility>
#include <vector>

#include "diff_drive_nav/planning/path_shortcut.h"

namespace diff_drive_nav
{
/// Which nodes a point tries to connect to.
struct ConnectionRule
{
  int max_neighbors = 0;     ///< k nearest (0: no limit)
  double radius = 0.0;       ///< Longest edge [cells] (0: no limit)
  int candidate_factor = 1;  ///< Look at candidate_factor * k nearest, keep k visible ones
};

class Roadmap
{
public:
  struct Edge
  {
    int to;
    double length;  ///< [cells]
  };

  /// Nodes lie in [0, width] x [0, height] (others go to the border buckets).
  Roadmap(double width, double height);

  std::size_t size() const { return nodes_.size(); }
  std::size_t edgeCount() const { return edge_count_; }
  const std::vector<Point2D>& nodes() const { return nodes_; }
  const std::vector<std::vector<Edge>>& adjacency() const { return adjacency_; }

  /// The collision-free edges from p to its nearest nodes under the rule, nearest first. With
  /// a bend (p is a corner node, see isTaut) and for candidates that are corner nodes, only taut
  /// edges are tried: the others never lie on a shortest path, and skipping them before the
  /// collision check keeps the roadmap sparse and its build cheap.
  std::vector<Edge> visibleEdges(const Point2D& p, const ConnectionRule& rule,
                                 const SegmentCheck& is_free, int bend = 0) const;

  /// Adds a node with the edges visibleEdges() found for it; bend: 0, or the node is at
  /// a convex obstacle corner whose bisector (away from the obstacle) has sign(x * y) = bend.
  void addNode(const Point2D& p, const std::vector<Edge>& edges, int bend = 0);

  /// Adds the undirected edge a - b unless the roadmap has it (a map update reconnects the nodes
  /// it kept to those it added); true when added.
  bool addEdge(int a, int b, double length);

  /// The addNode bend of node id (-1, 0 or 1).
  int bend(int id) const { return bend_[id]; }

  /// True when the line from a to b is tangent at both ends to the obstacle corners they sit
  /// at (bend 0: no corner): at a convex corner whose obstacle cell lies along -d (d the
  /// bisector away from it), the line leaves both of the corner's obstacle edges on one side
  /// exactly when (b - a).x * (b - a).y * d.x * d.y <= 0. A shortest path bends only at corners
  /// it wraps, along edges tangent there (the reduced visibility graph).
  static bool isTaut(const Point2D& a, int a_bend, const Point2D& b, int b_bend);

  /// Chooses the landmarks and stores the roadmap distances from them; call after adding nodes
  /// (the A* heuristic uses them; nodes added later have none, and edges added later may make
  /// the old bounds overestimate a little, so call it again after large additions).
  void placeLandmarks();

  /// The shortest path from `from` to `to` through the roadmap, each query point joined by its
  /// own edges for this search only. False when the roadmap does not connect them. Const, but
  /// not for two threads at once: it reuses the per-node search state (search_).
  bool shortestPath(const Point2D& from, const std::vector<Edge>& from_edges, const Point2D& to,
                    const std::vector<Edge>& to_edges, std::vector<Point2D>& path) const;

private:
  /// The nodes the rule lets p try, nearest first (ties by id).
  std::vector<int> connectionCandidates(const Point2D& p, const ConnectionRule& rule) const;
  int bucketCol(double x) const;
  int bucketRow(double y) const;
  /// goal_landmarks: (landmark, its distance to the goal) for the landmarks that reach the goal.
  double remainingLowerBound(int node, const Point2D& goal,
                             const std::vector<std::pair<int, double>>& goal_landmarks) const;

  std::vector<Point2D> nodes_;
  std::vector<std::vector<Edge>> adjacency_;
  std::vector<signed char> bend_;  ///< Per node: its addNode bend
  std::size_t edge_count_ = 0;
  int bucket_cols_ = 1, bucket_rows_ = 1;
  std::vector<std::vector<int>> buckets_;  ///< [row * bucket_cols_ + col]: node ids
  int landmark_count_ = 0;
  std::vector<double> landmark_distance_;  ///< [node * landmark_count_ + l]: d(L_l, node)

  /// shortestPath's per-node state, kept between queries: a query touches a small part of a
  /// large roadmap, and filling arrays of the roadmap's size for each one cost more than the
  /// search (a node's entries are valid when its stamp is the query's).
  struct SearchState
  {
    std::vector<unsigned> stamp;
    std::vector<double> cost, bound, goal_link;
    std::vector<int> parent;
    /// 16 bytes, not 24 with the cost it was pushed at: a stale entry (its node reached
    /// cheaper since) is told by its priority, which the node's current cost + bound undercuts.
    struct Open
    {
      double priority;  ///< cost + heuristic
      int id;
      bool operator>(const Open& other) const { return priority > other.priority; }
    };
    std::vector<Open> open;  ///< a binary heap (std::push_heap, std::greater)
    unsigned query = 0;
  };
  mutable SearchState search_;
};

/// Straight-line distance; std::hypot's overflow care is not needed on map coordinates and
/// costs several times more in the roadmap's hot loops.
inline double distance(const Point2D& a, const Point2D& b)
{
  const double dx = a.x - b.x, dy = a.y - b.y;
  return std::sqrt(dx * dx + dy * dy);
}

}  // namespace diff_drive_nav
