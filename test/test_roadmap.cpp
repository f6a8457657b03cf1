// The roadmap's nearest nodes (bucket grid) against brute force.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <utility>
#include <vector>

#include "../src/planning/roadmap.h"

namespace diff_drive_nav
{
namespace
{
TEST(Roadmap, VisibleEdgesAreTheKNearestNodesNearestFirst)
{
  // Clustered and spread nodes, some beyond the extent (they sit in the border buckets).
  Roadmap roadmap(50.0, 30.0);
  std::mt19937 random(5);
  std::uniform_real_distribution<double> x(-5.0, 55.0), y(-5.0, 35.0), near(20.0, 22.0);
  std::vector<Point2D> nodes;
  for (int i = 0; i < 400; ++i)
  {
    const Point2D p =
        i % 4 == 0 ? Point2D{near(random), near(random)} : Point2D{x(random), y(random)};
    roadmap.addNode(p, {});
    nodes.push_back(p);
  }
  const auto always = [](const Point2D&, const Point2D&) { return true; };
  for (const Point2D& q : {Point2D{21.0, 21.0}, Point2D{0.0, 0.0}, Point2D{49.9, 15.0},
                           Point2D{60.0, -3.0}, Point2D{10.3, 27.7}})
  {
    for (const ConnectionRule& rule : {ConnectionRule{7, 0.0, 1}, ConnectionRule{5, 0.0, 3},
                                       ConnectionRule{10, 6.0, 1}, ConnectionRule{0, 4.0, 1}})
    {
      std::vector<std::pair<double, int>> expected;
      for (int i = 0; i < static_cast<int>(nodes.size()); ++i)
        if (rule.radius <= 0.0 || distance(q, nodes[i]) <= rule.radius)
          expected.push_back({distance(q, nodes[i]), i});
      std::sort(expected.begin(), expected.end());
      if (rule.max_neighbors > 0 && expected.size() > static_cast<std::size_t>(rule.max_neighbors))
        expected.resize(rule.max_neighbors);
      const std::vector<Roadmap::Edge> edges = roadmap.visibleEdges(q, rule, always);
      ASSERT_EQ(edges.size(), expected.size()) << q.x << ", " << q.y;
      for (std::size_t k = 0; k < edges.size(); ++k)
      {
        EXPECT_EQ(edges[k].to, expected[k].second) << q.x << ", " << q.y << " #" << k;
        EXPECT_DOUBLE_EQ(edges[k].length, expected[k].first);
      }
    }
  }
  // Hidden candidates are skipped: the first k visible of candidate_factor * k nearest.
  const auto right_only = [](const Point2D& a, const Point2D& b) { return b.x >= a.x; };
  for (const Roadmap::Edge& edge : roadmap.visibleEdges({21.0, 21.0}, {5, 0.0, 4}, right_only))
    EXPECT_GE(nodes[edge.to].x, 21.0);
}

TEST(Roadmap, TautEdgesLeaveTheCornersObstacleOnOneSide)
{
  // A node at the corner (0, 0) of an obstacle cell in the lower-left quadrant (bisector
  // (+1, +1) away from it: bend +1). Lines of negative slope and the axes touch the cell only
  // at the corner; lines of positive slope run through the cell.
  const Point2D corner{0.0, 0.0};
  EXPECT_TRUE(Roadmap::isTaut(corner, 1, {3.0, -1.0}, 0));
  EXPECT_TRUE(Roadmap::isTaut(corner, 1, {-2.0, 5.0}, 0));
  EXPECT_TRUE(Roadmap::isTaut(corner, 1, {4.0, 0.0}, 0));
  EXPECT_TRUE(Roadmap::isTaut(corner, 1, {0.0, 4.0}, 0));
  EXPECT_FALSE(Roadmap::isTaut(corner, 1, {3.0, 1.0}, 0));
  EXPECT_FALSE(Roadmap::isTaut({-1.0, -2.0}, 0, corner, 1));  // the same from the other end
  // Bend -1 (obstacle cell lower-right or upper-left): the mirror image.
  EXPECT_TRUE(Roadmap::isTaut(corner, -1, {3.0, 1.0}, 0));
  EXPECT_FALSE(Roadmap::isTaut(corner, -1, {3.0, -1.0}, 0));
  // Both ends corners: taut at both or not kept.
  EXPECT_TRUE(Roadmap::isTaut(corner, 1, {3.0, -1.0}, 1));
  EXPECT_FALSE(Roadmap::isTaut(corner, 1, {3.0, -1.0}, -1));
  EXPECT_TRUE(Roadmap::isTaut(corner, 0, {3.0, 1.0}, 0));  // no corner: any edge
}

TEST(Roadmap, VisibleEdgesSkipEdgesThatAreNotTautWithoutCheckingThem)
{
  Roadmap roadmap(20.0, 20.0);
  roadmap.addNode({10.0, 10.0}, {}, 1);  // a corner node, bend +1
  roadmap.addNode({12.0, 9.0}, {}, 0);   // below-right of it: taut line
  roadmap.addNode({12.0, 11.0}, {}, 0);  // above-right: through the corner's obstacle cell
  roadmap.addNode({8.0, 12.0}, {}, 1);   // a corner up-left: taut at both
  int checks = 0;
  const SegmentCheck counting = [&](const Point2D&, const Point2D&)
  {
    ++checks;
    return true;
  };
  // A plain point connects to every node along a line taut at that node: from (11, 8) the
  // corners (10, 10) and (8, 12) lie up-left, on lines of negative slope.
  EXPECT_EQ(roadmap.visibleEdges({11.0, 8.0}, {10, 0.0, 1}, counting).size(), 4u);
  EXPECT_EQ(checks, 4);
  checks = 0;
  const std::vector<Roadmap::Edge> edges =
      roadmap.visibleEdges({10.5, 10.5}, {10, 0.0, 1}, counting, 1);
  std::vector<int> ids;
  for (const Roadmap::Edge& edge : edges)
    ids.push_back(edge.to);
  std::sort(ids.begin(), ids.end());
  EXPECT_EQ(ids, (std::vector<int>{1, 3}));
  EXPECT_EQ(checks, 2);  // the others were not checked
  // From a plain point the line to (10, 10) up-right of it runs through that corner's cell.
  checks = 0;
  EXPECT_EQ(roadmap.visibleEdges({9.0, 9.0}, {1, 0.0, 4}, counting).front().to, 1);
  EXPECT_EQ(checks, 1);
}

TEST(Roadmap, ShortestPathWithLandmarksIsTheGraphOptimum)
{
  // Random geometric graphs with several components, and a check that hides some edges: the
  // A* with the landmark bounds (computed on the compact edge arrays) finds the length of a
  // plain Dijkstra over the same edges, and no path between components.
  for (unsigned seed : {1u, 2u, 3u})
  {
    Roadmap roadmap(60.0, 40.0);
    std::mt19937 random(seed);
    std::uniform_real_distribution<double> x(0.0, 60.0), y(0.0, 40.0);
    const auto hidden = [](const Point2D& a, const Point2D& b)
    { return (a.x < 30.0) == (b.x < 30.0) || std::abs(a.y - 20.0) < 4.0; };
    std::vector<Point2D> nodes;
    for (int i = 0; i < 600; ++i)
    {
      Point2D p{x(random), y(random)};
      if (i % 7 == 0)
        p.x += 100.0;  // beyond the extent: a border bucket, its own component
      roadmap.addNode(p, roadmap.visibleEdges(p, {6, 0.0, 2}, hidden));
      nodes.push_back(p);
    }
    roadmap.placeLandmarks();
    const auto& adjacency = roadmap.adjacency();
    for (int query = 0; query < 20; ++query)
    {
      const int a = std::uniform_int_distribution<int>(0, 599)(random);
      const int b = std::uniform_int_distribution<int>(0, 599)(random);
      // Plain Dijkstra from a over the roadmap's edges.
      std::vector<double> best(nodes.size(), std::numeric_limits<double>::infinity());
      std::vector<std::pair<double, int>> open{{0.0, a}};
      best[a] = 0.0;
      while (!open.empty())
      {
        std::pop_heap(open.begin(), open.end(), std::greater<>());
        const auto [d, v] = open.back();
        open.pop_back();
        if (d > best[v])
          continue;
        for (const Roadmap::Edge& e : adjacency[v])
          if (d + e.length < best[e.to])
          {
            best[e.to] = d + e.length;
            open.push_back({best[e.to], e.to});
            std::push_heap(open.begin(), open.end(), std::greater<>());
          }
      }
      // Query points on the nodes themselves, joined to them by a zero-length edge.
      std::vector<Point2D> path;
      const bool found = roadmap.shortestPath(nodes[a], {{a, 0.0}}, nodes[b], {{b, 0.0}}, path);
      ASSERT_EQ(found, std::isfinite(best[b])) << seed << ": " << a << " -> " << b;
      if (!found)
        continue;
      double length = 0.0;
      for (std::size_t i = 1; i < path.size(); ++i)
        length += distance(path[i - 1], path[i]);
      EXPECT_NEAR(length, best[b], 1e-9) << seed << ": " << a << " -> " << b;
    }
  }
}

}  // namespace
}  // namespace diff_drive_nav
