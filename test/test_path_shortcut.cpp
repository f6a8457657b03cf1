// Path shortcutting against the analytic shortest path around a wall tip.
#include <gtest/gtest.h>

#include <cmath>

#include "diff_drive_nav/planning/path_shortcut.h"

namespace diff_drive_nav
{
namespace
{
constexpr double kExact = 1e-12;

/// A thin wall on x = 1 from y = -infinity up to its tip at y = 2.
bool avoidsWall(const Point2D& a, const Point2D& b)
{
  if ((a.x - 1.0) * (b.x - 1.0) >= 0.0)
    return !(a.x == 1.0 && a.y <= 2.0) && !(b.x == 1.0 && b.y <= 2.0);
  const double y_at_wall = a.y + (b.y - a.y) * (1.0 - a.x) / (b.x - a.x);
  return y_at_wall > 2.0;
}

bool alwaysFree(const Point2D&, const Point2D&)
{
  return true;
}

TEST(PathShortcut, FreeSpaceCollapsesToTheChord)
{
  const std::vector<Point2D> path = {{0, 0}, {0, 3}, {1, 3.5}, {3, 3}};
  const std::vector<Point2D> result = shortcutPath(path, alwaysFree);
  ASSERT_EQ(result.size(), 2u);
  EXPECT_NEAR(polylineLength(result), std::hypot(3.0, 3.0), kExact);
}

TEST(PathShortcut, EndpointsAndShortPathsAreKept)
{
  const std::vector<Point2D> two = {{1, 2}, {3, 4}};
  EXPECT_EQ(shortcutPath(two, alwaysFree).size(), 2u);
  const std::vector<Point2D> result =
      simplifyPath({{0, 0}, {0, 2.5}, {2, 2.5}, {2, 0}}, avoidsWall, 8);
  EXPECT_NEAR(result.front().x, 0.0, kExact);
  EXPECT_NEAR(result.front().y, 0.0, kExact);
  EXPECT_NEAR(result.back().x, 2.0, kExact);
  EXPECT_NEAR(result.back().y, 0.0, kExact);
}

TEST(PathShortcut, TightensAroundTheWallTipTowardsTheShortestPath)
{
  // Shortest path (0, 0) -> tip (1, 2) -> (2, 0): 2 sqrt(5).
  const std::vector<Point2D> detour = {{0, 0}, {0, 2.5}, {0.5, 3.0}, {2, 2.5}, {2, 0}};
  const double optimum = 2.0 * std::sqrt(5.0);
  const std::vector<Point2D> greedy = shortcutPath(detour, avoidsWall);
  const std::vector<Point2D> refined = simplifyPath(detour, avoidsWall, 12, 0.0);
  for (const auto* path : {&greedy, &refined})
    for (std::size_t i = 1; i < path->size(); ++i)
      EXPECT_TRUE(avoidsWall((*path)[i - 1], (*path)[i]));
  // Vertex-only shortcutting cannot cut the corner far; the corner-cutting rounds do.
  constexpr double kRefinedGap = 0.01;  // 1 % above the optimum
  EXPECT_GT(polylineLength(greedy), optimum * (1.0 + kRefinedGap));
  EXPECT_LT(polylineLength(refined), optimum * (1.0 + kRefinedGap));
  EXPECT_GE(polylineLength(refined), optimum - kExact);
}

TEST(PathShortcut, LengthNeverGrows)
{
  const std::vector<Point2D> detour = {{0, 0}, {-1, 1}, {0, 2.5}, {3, 4}, {2, 2.5}, {2, 0}};
  double previous = polylineLength(detour);
  for (int rounds = 0; rounds <= 6; ++rounds)
  {
    const double length = polylineLength(simplifyPath(detour, avoidsWall, rounds, 0.0));
    EXPECT_LE(length, previous + kExact) << rounds << " rounds";
    previous = length;
  }
}

}  // namespace
}  // namespace diff_drive_nav
