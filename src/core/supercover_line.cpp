#include "diff_drive_nav/core/supercover_line.h"

#include <algorithm>
#include <cmath>

namespace diff_drive_nav
{
namespace
{
/// Rows whose closed square [row, row + 1] meets the closed interval [low, high].
void rowsMeeting(double low, double high, int& first_row, int& last_row)
{
  first_row = static_cast<int>(std::ceil(low)) - 1;
  last_row = static_cast<int>(std::floor(high));
}
}  // namespace

bool visitSupercoverCells(double x0, double y0, double x1, double y1, const CellVisitor& visitor)
{
  if (!std::isfinite(x0) || !std::isfinite(y0) || !std::isfinite(x1) || !std::isfinite(y1))
    return false;
  // Walk from left to right; the set of cells does not depend on the direction.
  if (x1 < x0)
  {
    std::swap(x0, x1);
    std::swap(y0, y1);
  }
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
    int first_row = 0, last_row = 0;
    rowsMeeting(std::min(strip_y0, strip_y1), std::max(strip_y0, strip_y1), first_row, last_row);
    for (int row = first_row; row <= last_row; ++row)
      if (!visitor({col, row}))
        return false;
  }
  return true;
}

}  // namespace diff_drive_nav
