/// \file
/// The benchmarks' grid baseline: 8-connected A* with octile costs, as Moving AI's .scen
/// optima are measured.
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <utility>
#include <vector>

#include "diff_drive_nav/core/occupancy_grid.h"

namespace diff_drive_nav
{
/// The 8-connected grid A* of the Moving AI octile convention (no corner cutting), from cell
/// centre to cell centre; returns the path length [cells] or infinity.
inline double gridAStar(const OccupancyGrid& grid, CellIndex start, CellIndex goal)
{
  const int width = grid.width();
  const auto free = [&](int col, int row) {
    return grid.contains({col, row}) && grid.at({col, row}) == kFreeCell;
  };
  const auto octile = [&](int col, int row)
  {
    const double dx = std::abs(col - goal.col), dy = std::abs(row - goal.row);
    return std::max(dx, dy) + (std::sqrt(2.0) - 1.0) * std::min(dx, dy);
  };
  std::vector<double> cost(grid.data().size(), std::numeric_limits<double>::infinity());
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  cost[grid.index(start)] = 0.0;
  open.push({octile(start.col, start.row), grid.index(start)});
  while (!open.empty())
  {
    const auto [priority, index] = open.top();
    open.pop();
    const int col = index % width, row = index / width;
    if (col == goal.col && row == goal.row)
      return cost[index];
    if (priority > cost[index] + octile(col, row))
      continue;
    for (int dy = -1; dy <= 1; ++dy)
    {
      for (int dx = -1; dx <= 1; ++dx)
      {
        if ((dx == 0 && dy == 0) || !free(col + dx, row + dy))
          continue;
        if (dx != 0 && dy != 0 && (!free(col + dx, row) || !free(col, row + dy)))
          continue;  // no corner cutting
        const int next = (row + dy) * width + col + dx;
        const double next_cost = cost[index] + ((dx != 0 && dy != 0) ? std::sqrt(2.0) : 1.0);
        if (next_cost < cost[next])
        {
          cost[next] = next_cost;
          open.push({next_cost + octile(col + dx, row + dy), next});
        }
      }
    }
  }
  return std::numeric_limits<double>::infinity();
}

}  // namespace diff_drive_nav
