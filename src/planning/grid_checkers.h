/// \file
/// OMPL's validity checker and motion validator on the exact clearance field, and cell walks on
/// an occupancy grid (internal to the planning library). States are points in grid coordinates
/// [cells] (see OccupancyGrid::worldToGrid).
#pragma once

#include <ompl/base/MotionValidator.h>
#include <ompl/base/StateValidityChecker.h>

#include <functional>

#include "diff_drive_nav/core/inflation.h"
#include "diff_drive_nav/core/occupancy_grid.h"
#include "diff_drive_nav/core/supercover_line.h"

namespace diff_drive_nav
{
/// The free cells of an inflated grid.
inline bool isFreeValue(std::int8_t value)
{
  return value == kFreeCell;
}

/// Which cell values a point may occupy.
using CellPredicate = std::function<bool(std::int8_t value)>;

/// True when (grid_x, grid_y) [cells] lies in a cell of the grid that passes is_allowed.
bool isPointAllowed(const OccupancyGrid& grid, double grid_x, double grid_y,
                    const CellPredicate& is_allowed);

/// True when every cell the segment touches (supercover) is on the grid and passes is_allowed,
/// a callable bool(std::int8_t) (a template: it runs for every cell of every check).
template <typename Predicate>
bool isSegmentAllowed(const OccupancyGrid& grid, double x0, double y0, double x1, double y1,
                      Predicate&& is_allowed)
{
  return visitSupercoverCells(x0, y0, x1, y1,
                              [&](const CellIndex& cell)
                              { return grid.contains(cell) && is_allowed(grid.at(cell)); });
}

/// A state is valid when it is admissible on the clearance field (ClearanceField::isAdmissible).
class ClearanceValidityChecker : public ompl::base::StateValidityChecker
{
public:
  ClearanceValidityChecker(const ompl::base::SpaceInformationPtr& si, const ClearanceField& field);
  bool isValid(const ompl::base::State* state) const override;
  double clearance(const ompl::base::State* state) const override;

private:
  const ClearanceField& field_;
};

/// A motion is valid when every point of its straight segment is admissible
/// (ClearanceField::isSegmentAdmissible: sphere tracing, exact near obstacles).
class ClearanceMotionValidator : public ompl::base::MotionValidator
{
public:
  ClearanceMotionValidator(const ompl::base::SpaceInformationPtr& si, const ClearanceField& field);
  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2) const override;
  /// Also reports the last valid state, found by bisection to kLastValidFractionTolerance.
  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2,
                   std::pair<ompl::base::State*, double>& last_valid) const override;

private:
  const ClearanceField& field_;
};

}  // namespace diff_drive_nav
