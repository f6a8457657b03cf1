// The roadmap's nearest nodes (bucket grid) against brute force.
#include <gtest/gtest.h>

#include <algorithm>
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

}  // namespace
}  // namespace diff_drive_nav
