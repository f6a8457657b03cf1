/// \file
/// The cells a straight segment touches on a unit grid (a supercover line), for collision checks
/// that may not skip a cell at any resolution.
#pragma once

#include <functional>

#include "diff_drive_nav/core/occupancy_grid.h"

namespace diff_drive_nav
{
/// Called for each cell; returning false stops the walk early.
using CellVisitor = std::function<bool(const CellIndex& cell)>;

/// Visits every cell whose closed unit square [col, col + 1] x [row, row + 1] the closed segment
/// from (x0, y0) to (x1, y1) meets, given in grid coordinates (cells; see
/// OccupancyGrid::worldToGrid). Conservative on purpose: a segment through a cell corner visits
/// all cells sharing that corner, one along a grid line visits the cells on both sides. Cells may
/// lie off the grid (negative or too large indices): the visitor decides what they mean.
/// Each cell is visited once, column by column.
/// \return false when the visitor stopped the walk or an endpoint is not finite, true otherwise
bool visitSupercoverCells(double x0, double y0, double x1, double y1, const CellVisitor& visitor);

}  // namespace diff_drive_nav
