#include "diff_drive_nav/core/cubic_spline.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace diff_drive_nav
{
namespace
{
void requireIncreasingKnots(const std::vector<double>& knot_times)
{
  for (std::size_t i = 0; i < knot_times.size(); ++i)
  {
    if (!std::isfinite(knot_times[i]))
      throw std::invalid_argument("knot time " + std::to_string(i) + " is not finite");
    if (i > 0 && !(knot_times[i] > knot_times[i - 1]))
      throw std::invalid_argument("knot times must increase strictly: t_" + std::to_string(i) +
                                  " = " + std::to_string(knot_times[i]) + " <= t_" +
                                  std::to_string(i - 1) + " = " +
                                  std::to_string(knot_times[i - 1]));
  }
}

/// The cubic of one segment from its end values and end slopes (cubic Hermite form).
CubicSegment hermiteSegment(double duration, double start_value, double end_value,
                            double start_slope, double end_slope)
{
  const double mean_slope = (end_value - start_value) / duration;
  CubicSegment segment;
  segment.d = start_value;
  segment.c = start_slope;
  segment.b = (3.0 * mean_slope - 2.0 * start_slope - end_slope) / duration;
  segment.a = (start_slope + end_slope - 2.0 * mean_slope) / (duration * duration);
  return segment;
}

/// Slopes m_0..m_n at every knot: m_0, m_n given, the inner ones making the second derivative
/// continuous. Row i (1 <= i < n) is the C2 condition at knot i:
///   m_{i-1} / h_{i-1} + 2 (1 / h_{i-1} + 1 / h_i) m_i + m_{i+1} / h_i
///     = 3 (delta_{i-1} / h_{i-1} + delta_i / h_i),   delta_i = (y_{i+1} - y_i) / h_i,
/// with the known m_0, m_n moved to the right-hand side. The system is tridiagonal and strictly
/// diagonally dominant, so the Thomas algorithm solves it without pivoting; its rows are built
/// on the fly, so a fit touches two work arrays only (on large fits fresh memory, with its page
/// faults, cost more than the arithmetic).
Eigen::VectorXd knotSlopes(const std::vector<double>& knot_times, const std::vector<double>& values,
                           double start_slope, double end_slope)
{
  const std::size_t last = knot_times.size() - 1;  // n
  Eigen::VectorXd slopes(static_cast<Eigen::Index>(last + 1));
  Eigen::VectorXd eliminated_upper(static_cast<Eigen::Index>(last + 1));
  slopes[0] = start_slope;
  slopes[static_cast<Eigen::Index>(last)] = end_slope;
  eliminated_upper[0] = 0.0;
  // Forward sweep: slopes[i] holds the eliminated right-hand side of row i.
  for (std::size_t i = 1; i < last; ++i)
  {
    const double inverse_before = 1.0 / (knot_times[i] - knot_times[i - 1]);
    const double inverse_after = 1.0 / (knot_times[i + 1] - knot_times[i]);
    double rhs = 3.0 * ((values[i] - values[i - 1]) * inverse_before * inverse_before +
                        (values[i + 1] - values[i]) * inverse_after * inverse_after);
    double lower = inverse_before, upper = inverse_after;
    if (i == 1)  // m_0 is known
    {
      rhs -= lower * start_slope;
      lower = 0.0;
    }
    if (i + 1 == last)  // m_n is known
    {
      rhs -= upper * end_slope;
      upper = 0.0;
    }
    const auto row = static_cast<Eigen::Index>(i);
    const double pivot = 2.0 * (inverse_before + inverse_after) - lower * eliminated_upper[row - 1];
    eliminated_upper[row] = upper / pivot;
    slopes[row] = (rhs - lower * slopes[row - 1]) / pivot;  // lower = 0 in row 1
  }
  // Back substitution; row n - 1 has no upper term left.
  for (auto row = static_cast<Eigen::Index>(last) - 2; row >= 1; --row)
    slopes[row] -= eliminated_upper[row] * slopes[row + 1];
  return slopes;
}
}  // namespace

PiecewiseCubic::PiecewiseCubic(std::vector<double> knot_times, std::vector<CubicSegment> segments)
    : knot_times_(std::move(knot_times)), segments_(std::move(segments))
{
  if (segments_.empty() && knot_times_.size() <= 1)
  {
    knot_times_.clear();
    return;
  }
  if (knot_times_.size() != segments_.size() + 1)
    throw std::invalid_argument("a piecewise cubic of " + std::to_string(segments_.size()) +
                                " segments needs " + std::to_string(segments_.size() + 1) +
                                " knot times, got " + std::to_string(knot_times_.size()));
  requireIncreasingKnots(knot_times_);
}

std::size_t PiecewiseCubic::segmentIndex(double t) const
{
  // The first knot strictly after t ends the segment that holds t.
  const auto after = std::upper_bound(knot_times_.begin() + 1, knot_times_.end() - 1, t);
  return static_cast<std::size_t>(after - (knot_times_.begin() + 1));
}

CubicSample PiecewiseCubic::evaluate(double t) const
{
  CubicSample sample;
  if (t < startTime())
  {
    sample.value = segments_.front().d;
    return sample;
  }
  if (t > endTime())
  {
    const CubicSegment& last = segments_.back();
    sample.value = last.value(endTime() - knot_times_[segments_.size() - 1]);
    return sample;
  }
  const std::size_t index = segmentIndex(t);
  const CubicSegment& segment = segments_[index];
  const double s = t - knot_times_[index];
  sample.value = segment.value(s);
  sample.first = segment.firstDerivative(s);
  sample.second = segment.secondDerivative(s);
  sample.third = segment.thirdDerivative();
  return sample;
}

PiecewiseCubic fitClampedCubicSpline(const std::vector<double>& knot_times,
                                     const std::vector<double>& values, double start_slope,
                                     double end_slope)
{
  if (knot_times.size() < 2)
    throw std::invalid_argument("a cubic spline needs at least two knots, got " +
                                std::to_string(knot_times.size()));
  if (values.size() != knot_times.size())
    throw std::invalid_argument(
        "a cubic spline needs one value per knot: " + std::to_string(values.size()) +
        " values for " + std::to_string(knot_times.size()) + " knots");
  requireIncreasingKnots(knot_times);
  for (std::size_t i = 0; i < values.size(); ++i)
    if (!std::isfinite(values[i]))
      throw std::invalid_argument("spline value " + std::to_string(i) + " is not finite");
  if (!std::isfinite(start_slope) || !std::isfinite(end_slope))
    throw std::invalid_argument("spline end slopes must be finite");

  const Eigen::VectorXd slopes = knotSlopes(knot_times, values, start_slope, end_slope);
  std::vector<CubicSegment> segments(knot_times.size() - 1);
  for (std::size_t i = 0; i < segments.size(); ++i)
  {
    const auto knot = static_cast<Eigen::Index>(i);
    segments[i] = hermiteSegment(knot_times[i + 1] - knot_times[i], values[i], values[i + 1],
                                 slopes[knot], slopes[knot + 1]);
  }
  return PiecewiseCubic(knot_times, std::move(segments));
}

}  // namespace diff_drive_nav
