#include "grid_checkers.h"

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>

#include <cmath>

namespace diff_drive_nav
{
namespace
{
/// Precision of the last valid point of a blocked motion, as a fraction of the motion.
constexpr double kLastValidFractionTolerance = 1e-4;

const double* coordinates(const ompl::base::State* state)
{
  return state->as<ompl::base::RealVectorStateSpace::StateType>()->values;
}
}  // namespace

bool isPointAllowed(const OccupancyGrid& grid, double grid_x, double grid_y,
                    const CellPredicate& is_allowed)
{
  if (!std::isfinite(grid_x) || !std::isfinite(grid_y))
    return false;
  const CellIndex cell{static_cast<int>(std::floor(grid_x)), static_cast<int>(std::floor(grid_y))};
  return grid.contains(cell) && is_allowed(grid.at(cell));
}

ClearanceValidityChecker::ClearanceValidityChecker(const ompl::base::SpaceInformationPtr& si,
                                                   const ClearanceField& field)
    : ompl::base::StateValidityChecker(si), field_(field)
{
}

bool ClearanceValidityChecker::isValid(const ompl::base::State* state) const
{
  const double* p = coordinates(state);
  return field_.isAdmissible(p[0], p[1]);
}

double ClearanceValidityChecker::clearance(const ompl::base::State* state) const
{
  const double* p = coordinates(state);
  return field_.clearance(p[0], p[1]) - field_.requiredClearance();
}

ClearanceMotionValidator::ClearanceMotionValidator(const ompl::base::SpaceInformationPtr& si,
                                                   const ClearanceField& field)
    : ompl::base::MotionValidator(si), field_(field)
{
}

bool ClearanceMotionValidator::checkMotion(const ompl::base::State* s1,
                                           const ompl::base::State* s2) const
{
  const double* a = coordinates(s1);
  const double* b = coordinates(s2);
  const bool valid = field_.isSegmentAdmissible(a[0], a[1], b[0], b[1]);
  if (valid)
    ++valid_;
  else
    ++invalid_;
  return valid;
}

bool ClearanceMotionValidator::checkMotion(const ompl::base::State* s1, const ompl::base::State* s2,
                                           std::pair<ompl::base::State*, double>& last_valid) const
{
  if (checkMotion(s1, s2))
    return true;
  const double* a = coordinates(s1);
  const double* b = coordinates(s2);
  // Bisection on the fraction t of the motion whose prefix [0, t] is still free.
  double free_fraction = 0.0, blocked_fraction = 1.0;
  while (blocked_fraction - free_fraction > kLastValidFractionTolerance)
  {
    const double t = 0.5 * (free_fraction + blocked_fraction);
    const bool prefix_free =
        field_.isSegmentAdmissible(a[0], a[1], a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]));
    (prefix_free ? free_fraction : blocked_fraction) = t;
  }
  if (last_valid.first != nullptr)
    si_->getStateSpace()->interpolate(s1, s2, free_fraction, last_valid.first);
  last_valid.second = free_fraction;
  return false;
}

}  // namespace diff_drive_nav
