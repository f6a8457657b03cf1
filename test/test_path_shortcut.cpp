// Path shortcutting against the analytic shortest path around a wall tip.
#include <gtest/gtest.h>

#include <algorithm>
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

TEST(PathShortcut, TightVerticesAreKeptWithoutAnyCheck)
{
  // A path over the wall tip at (1, 2.001): taut there. Declared tight, the tip stays and no
  // check is spent on cutting it; the loose vertex (0, 1) is still cut (checks are spent).
  const std::vector<Point2D> path = {{0, 0}, {0, 1}, {1, 2.001}, {2, 0}};
  int checks = 0;
  const SegmentCheck counting = [&](const Point2D& a, const Point2D& b)
  {
    ++checks;
    return avoidsWall(a, b);
  };
  const auto tip_is_tight = [](const Point2D&, const Point2D& v, const Point2D&)
  { return v.x == 1.0 && v.y == 2.001; };
  const std::vector<Point2D> result = simplifyPath(path, counting, 8, 0.0, tip_is_tight);
  EXPECT_GT(checks, 0);
  ASSERT_GE(result.size(), 3u);
  EXPECT_EQ(std::count_if(result.begin(), result.end(),
                          [](const Point2D& p) { return p.x == 1.0 && p.y == 2.001; }),
            1);
  EXPECT_LE(polylineLength(result), polylineLength(path));
  // Every vertex tight and no shortcut possible: the only checks are those of the plain pass.
  const std::vector<Point2D> taut = {{0, 0}, {1, 2.001}, {2, 0}};
  checks = 0;
  const auto all_tight = [](const Point2D&, const Point2D&, const Point2D&) { return true; };
  EXPECT_EQ(simplifyPath(taut, counting, 8, 0.0, all_tight).size(), 3u);
  const int plain_checks = checks;
  checks = 0;
  simplifyPath(taut, counting, 8, 0.0);
  EXPECT_GT(checks, plain_checks);  // without the predicate the tip's cuts are tried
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

TEST(PathShortcut, CloseVerticesMergeIntoTheCornerOfTheirOuterSegments)
{
  // Around the wall tip (1, 2): the segments into the cluster point at (1, 2.5) from both
  // sides; the merged corner is where the lines (0, 0) -> (0.98, 2.45) and (2, 0) -> (1.02,
  // 2.45) meet: (1, 2.5), outside the wall.
  constexpr double kMinSpacing = 0.1;
  const std::vector<Point2D> cluster = {{0, 0}, {0.98, 2.45}, {1.02, 2.45}, {2, 0}};
  const std::vector<Point2D> merged = mergeCloseVertices(cluster, kMinSpacing, avoidsWall);
  ASSERT_EQ(merged.size(), 3u);
  EXPECT_NEAR(merged[1].x, 1.0, 1e-9);
  EXPECT_NEAR(merged[1].y, 2.5, 1e-9);
  for (std::size_t i = 1; i < merged.size(); ++i)
    EXPECT_TRUE(avoidsWall(merged[i - 1], merged[i]));

  // Vertices far enough apart stay, and so does a pair whose corner would hit the wall.
  const std::vector<Point2D> spread = {{0, 0}, {0.5, 2.5}, {1.5, 2.5}, {2, 0}};
  EXPECT_EQ(mergeCloseVertices(spread, kMinSpacing, avoidsWall).size(), 4u);
  const auto never_free = [](const Point2D&, const Point2D&) { return false; };
  EXPECT_EQ(mergeCloseVertices(cluster, kMinSpacing, never_free).size(), 4u);
}

}  // namespace
}  // namespace diff_drive_nav
