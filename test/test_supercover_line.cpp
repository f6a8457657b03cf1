// The supercover line against brute force: every cell whose closed square meets the segment.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>
#include <utility>

#include "diff_drive_nav/core/supercover_line.h"

namespace diff_drive_nav
{
namespace
{
using Cells = std::set<std::pair<int, int>>;

/// Liang-Barsky clipping with closed bounds: does the closed segment meet the closed square?
bool segmentMeetsCell(double x0, double y0, double x1, double y1, int col, int row)
{
  const double dx = x1 - x0, dy = y1 - y0;
  const double p[4] = {-dx, dx, -dy, dy};
  const double q[4] = {x0 - col, col + 1.0 - x0, y0 - row, row + 1.0 - y0};
  double t_enter = 0.0, t_leave = 1.0;
  for (int i = 0; i < 4; ++i)
  {
    if (p[i] == 0.0)
    {
      if (q[i] < 0.0)
        return false;
      continue;
    }
    const double t = q[i] / p[i];
    if (p[i] < 0.0)
      t_enter = std::max(t_enter, t);
    else
      t_leave = std::min(t_leave, t);
  }
  return t_enter <= t_leave;
}

Cells bruteForce(double x0, double y0, double x1, double y1)
{
  Cells cells;
  const int col_low = static_cast<int>(std::floor(std::min(x0, x1))) - 1;
  const int col_high = static_cast<int>(std::floor(std::max(x0, x1))) + 1;
  const int row_low = static_cast<int>(std::floor(std::min(y0, y1))) - 1;
  const int row_high = static_cast<int>(std::floor(std::max(y0, y1))) + 1;
  for (int col = col_low; col <= col_high; ++col)
    for (int row = row_low; row <= row_high; ++row)
      if (segmentMeetsCell(x0, y0, x1, y1, col, row))
        cells.insert({col, row});
  return cells;
}

/// The visited cells, and how often each was visited.
std::map<std::pair<int, int>, int> walk(double x0, double y0, double x1, double y1)
{
  std::map<std::pair<int, int>, int> visits;
  visitSupercoverCells(x0, y0, x1, y1,
                       [&](const CellIndex& cell)
                       {
                         ++visits[{cell.col, cell.row}];
                         return true;
                       });
  return visits;
}

void expectSameAsBruteForce(double x0, double y0, double x1, double y1)
{
  const auto visits = walk(x0, y0, x1, y1);
  Cells visited;
  for (const auto& [cell, count] : visits)
  {
    visited.insert(cell);
    EXPECT_EQ(count, 1) << "cell (" << cell.first << ", " << cell.second << ") visited twice";
  }
  EXPECT_EQ(visited, bruteForce(x0, y0, x1, y1))
      << "segment (" << x0 << ", " << y0 << ") -> (" << x1 << ", " << y1 << ")";
}

TEST(SupercoverLine, RandomSegmentsMatchBruteForce)
{
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> coordinate(-3.0, 13.0);
  for (int i = 0; i < 2000; ++i)
    expectSameAsBruteForce(coordinate(rng), coordinate(rng), coordinate(rng), coordinate(rng));
}

TEST(SupercoverLine, ShallowLongSegmentsSkipNoCell)
{
  // A nearly horizontal segment: each column meets one or two rows; a DDA that steps by a
  // fixed length would skip the row changes.
  expectSameAsBruteForce(0.3, 0.7, 400.6, 3.2);
  expectSameAsBruteForce(0.3, 0.7, 0.9, 300.2);
}

TEST(SupercoverLine, CornersAndGridLinesTouchBothSides)
{
  // Through the corners (1, 1) and (2, 2): the side cells sharing each corner are visited.
  expectSameAsBruteForce(0.5, 0.5, 2.5, 2.5);
  const auto diagonal = walk(0.5, 0.5, 2.5, 2.5);
  EXPECT_EQ(diagonal.count({1, 0}), 1u);
  EXPECT_EQ(diagonal.count({0, 1}), 1u);
  EXPECT_EQ(diagonal.size(), 7u);
  // Along the grid line x = 2: both columns 1 and 2.
  expectSameAsBruteForce(2.0, 0.5, 2.0, 3.5);
  const auto vertical = walk(2.0, 0.5, 2.0, 3.5);
  EXPECT_EQ(vertical.size(), 8u);
  // A single point inside a cell.
  const auto point = walk(4.5, 4.5, 4.5, 4.5);
  ASSERT_EQ(point.size(), 1u);
  EXPECT_EQ(point.begin()->first, std::make_pair(4, 4));
}

TEST(SupercoverLine, DirectionDoesNotMatter)
{
  const auto forward = walk(1.2, 7.9, 6.4, 0.3);
  const auto backward = walk(6.4, 0.3, 1.2, 7.9);
  EXPECT_EQ(forward, backward);
}

TEST(SupercoverLine, VisitorStopsTheWalk)
{
  int visited = 0;
  const bool completed = visitSupercoverCells(0.5, 0.5, 9.5, 0.5,
                                              [&](const CellIndex& cell)
                                              {
                                                ++visited;
                                                return cell.col < 3;
                                              });
  EXPECT_FALSE(completed);
  EXPECT_EQ(visited, 4);
}

TEST(SupercoverLine, NonFiniteEndpointsVisitNothing)
{
  int visited = 0;
  EXPECT_FALSE(visitSupercoverCells(0.5, NAN, 9.5, 0.5,
                                    [&](const CellIndex&)
                                    {
                                      ++visited;
                                      return true;
                                    }));
  EXPECT_EQ(visited, 0);
}

}  // namespace
}  // namespace diff_drive_nav
