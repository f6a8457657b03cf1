/// \file
/// The cells a straight segment touches on a unit grid (a supercover line), for collision checks
/// that may not skip a cell at any resolution.
#pragma once

#include <algorithm>
#include <cmath>
#include <utility>

#include "diff_drive_nav/core/occupancy_grid.h"

namespace diff_drive_nav
{
/// Visits every cell whose closed unit square [col, col + 1] x [row, row + 1] the closed segment
/// from (x0, y0) to (x1, y1) meets, given in grid coordinates (cells; see
/// OccupancyGrid::worldToGrid). Conservative on purpose: a segment through a cell corner visits
/// all cells sharing that corner, one along a grid line visits the cells on both sides. Cells may
/// lie off the grid (negative or too large indices): the visitor decides what they mean.
/// Each cell is visited once, column by column. A template, so that the visitor (called for
/// every cell of every collision check) is inlined.
/// \param visitor  Callable bool(const CellIndex&); returning false stops the walk early
/// \return false when the visitor stopped the walk or an endpoint is not finite, true otherwise
template <typename Visitor>
bool visitSupercoverCells(double x0, double y0, double x1, double y1, Visitor&& visitor)
{
  if (!std::isfinite(x0) || !std::isfinite(y0) || !std::isfinite(x1) || !std::isfinite(y1))
    return false;
  // Walk from left to right; the set of cells does not depend on the direction.
  if (x1 < x0)
  {
    std::swap(x0, x1);
    std::swap(y0, y1);
  }
  // Closed squares: column c meets [x0, x1] iff c <= x1 and c + 1 >= x0 (rows alike).
  const int first_col = static_cast<int>(std::ceil(x0)) - 1;
  const int last_col = static_cast<int>(std::floor(x1));
  const double dx = x1 - x0;
  for (int col = first_col; col <= last_col; ++col)
  {
    // The part of the segment inside the column's closed strip [col, col + 1].
    double strip_y0 = y0, strip_y1 = y1;
    if (dx > 0.0)
    {
      const double enter_x = std::max(x0, static_cast<double>(col));
      const double leave_x = std::min(x1, static_cast<double>(col + 1));
      strip_y0 = y0 + (y1 - y0) * (enter_x - x0) / dx;
      strip_y1 = y0 + (y1 - y0) * (leave_x - x0) / dx;
    }
    const int first_row = static_cast<int>(std::ceil(std::min(strip_y0, strip_y1))) - 1;
    const int last_row = static_cast<int>(std::floor(std::max(strip_y0, strip_y1)));
    for (int row = first_row; row <= last_row; ++row)
      if (!visitor(CellIndex{col, row}))
        return false;
  }
  return true;
}

}  // namespace diff_drive_nav
