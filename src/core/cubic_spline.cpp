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

/// Solves the tridiagonal system lower_i x_{i-1} + diagonal_i x_i + upper_i x_{i+1} = rhs_i
/// (lower_0 and upper_{m-1} unused) by the Thomas algorithm, which needs no pivoting because
/// the spline's system is strictly diagonally dominant.
Eigen::VectorXd solveTridiagonal(const Eigen::VectorXd& lower, Eigen::VectorXd diagonal,
                                 const Eigen::VectorXd& upper, Eigen::VectorXd rhs)
{
  const Eigen::Index size = diagonal.size();
  for (Eigen::Index i = 1; i < size; ++i)
  {
    const double factor = lower[i] / diagonal[i - 1];
    diagonal[i] -= factor * upper[i - 1];
    rhs[i] -= factor * rhs[i - 1];
  }
  Eigen::VectorXd solution(size);
  for (Eigen::Index i = size - 1; i >= 0; --i)
  {
    const double next = i + 1 < size ? upper[i] * solution[i + 1] : 0.0;
    solution[i] = (rhs[i] - next) / diagonal[i];
  }
  return solution;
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

/// Slopes at the inner knots that make the second derivative continuous there. Row i - 1 is
/// the C2 condition at knot i:
///   m_{i-1} / h_{i-1} + 2 (1 / h_{i-1} + 1 / h_i) m_i + m_{i+1} / h_i
///     = 3 (delta_{i-1} / h_{i-1} + delta_i / h_i),   delta_i = (y_{i+1} - y_i) / h_i,
/// with the known end slopes m_0, m_n moved to the right-hand side.
Eigen::VectorXd innerKnotSlopes(const std::vector<double>& knot_times,
                                const std::vector<double>& values, double start_slope,
                                double end_slope)
{
  const Eigen::Index inner = static_cast<Eigen::Index>(knot_times.size()) - 2;
  Eigen::VectorXd lower(inner), diagonal(inner), upper(inner), rhs(inner);
  for (Eigen::Index row = 0; row < inner; ++row)
  {
    const std::size_t i = static_cast<std::size_t>(row) + 1;
    const double inverse_before = 1.0 / (knot_times[i] - knot_times[i - 1]);
    const double inverse_after = 1.0 / (knot_times[i + 1] - knot_times[i]);
    const double slope_before = (values[i] - values[i - 1]) * inverse_before;
    const double slope_after = (values[i + 1] - values[i]) * inverse_after;
    lower[row] = inverse_before;
    diagonal[row] = 2.0 * (inverse_before + inverse_after);
    upper[row] = inverse_after;
    rhs[row] = 3.0 * (slope_before * inverse_before + slope_after * inverse_after);
  }
  if (inner > 0)
  {
    rhs[0] -= lower[0] * start_slope;
    rhs[inner - 1] -= upper[inner - 1] * end_slope;
  }
  return solveTridiagonal(lower, diagonal, upper, rhs);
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

  const Eigen::VectorXd inner = innerKnotSlopes(knot_times, values, start_slope, end_slope);
  const std::size_t segment_count = knot_times.size() - 1;
  auto slope = [&](std::size_t knot)
  {
    if (knot == 0)
      return start_slope;
    if (knot == segment_count)
      return end_slope;
    return inner[static_cast<Eigen::Index>(knot) - 1];
  };
  std::vector<CubicSegment> segments(segment_count);
  for (std::size_t i = 0; i < segment_count; ++i)
    segments[i] = hermiteSegment(knot_times[i + 1] - knot_times[i], values[i], values[i + 1],
                                 slope(i), slope(i + 1));
  return PiecewiseCubic(knot_times, std::move(segments));
}

}  // namespace diff_drive_nav
