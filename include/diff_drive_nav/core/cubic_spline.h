/// \file
/// Piecewise cubic polynomials in local segment time and the clamped cubic spline of SPEC §3:
/// one C2 chain of cubics per axis through timed values, with prescribed end slopes.
#pragma once

#include <cstddef>
#include <vector>

namespace diff_drive_nav
{
/// One cubic p(s) = a s^3 + b s^2 + c s + d in the segment's local time s = t - t_start [s].
/// Local time keeps the coefficients well conditioned however late the segment starts.
struct CubicSegment
{
  double a = 0.0;  ///< [unit/s^3]
  double b = 0.0;  ///< [unit/s^2]
  double c = 0.0;  ///< [unit/s]
  double d = 0.0;  ///< [unit]

  double value(double s) const { return ((a * s + b) * s + c) * s + d; }
  double firstDerivative(double s) const { return (3.0 * a * s + 2.0 * b) * s + c; }
  double secondDerivative(double s) const { return 6.0 * a * s + 2.0 * b; }
  double thirdDerivative() const { return 6.0 * a; }
};

/// Value and derivatives of a piecewise cubic at one time.
struct CubicSample
{
  double value = 0.0;   ///< [unit]
  double first = 0.0;   ///< [unit/s]
  double second = 0.0;  ///< [unit/s^2]
  double third = 0.0;   ///< [unit/s^3]
};

/// A chain of cubics over the knots t_0 < t_1 < ... < t_n; segment i covers [t_i, t_{i+1}] and
/// is written in its local time s = t - t_i. An empty chain (no segment) is allowed.
class PiecewiseCubic
{
public:
  PiecewiseCubic() = default;

  /// \param knot_times  n + 1 finite, strictly increasing knot times [s]
  /// \param segments    n cubics, segment i in the local time of knot i
  /// \throws std::invalid_argument when the sizes disagree or the knots are not increasing
  PiecewiseCubic(std::vector<double> knot_times, std::vector<CubicSegment> segments);

  bool empty() const { return segments_.empty(); }
  std::size_t segmentCount() const { return segments_.size(); }
  const std::vector<double>& knotTimes() const { return knot_times_; }  ///< [s]
  const std::vector<CubicSegment>& segments() const { return segments_; }
  double startTime() const { return knot_times_.front(); }  ///< t_0 [s]; not for an empty chain
  double endTime() const { return knot_times_.back(); }     ///< t_n [s]; not for an empty chain

  /// Index of the segment that holds t (binary search); t outside [t_0, t_n] gives the first or
  /// the last segment, a knot t_i (0 < i < n) the segment that starts there.
  std::size_t segmentIndex(double t) const;

  /// Value and derivatives at time t [s]. Outside [t_0, t_n] the chain is held at its end value
  /// with every derivative zero (at rest before the start and after the end).
  /// \pre !empty()
  CubicSample evaluate(double t) const;

private:
  std::vector<double> knot_times_;
  std::vector<CubicSegment> segments_;
};

/// The clamped cubic spline of SPEC §3 for one axis: the unique C2 chain of cubics through
/// (t_i, values_i) with first derivative start_slope at t_0 and end_slope at t_n (the 4n
/// conditions I-III). The 4n x 4n system reduces to a tridiagonal, strictly diagonally
/// dominant one in the n - 1 inner knot slopes (C2 at each inner knot), solved in O(n) by the
/// Thomas algorithm; each segment is then the cubic Hermite polynomial of its end values and
/// slopes, which makes conditions I, II (C1) and III hold by construction.
/// \param knot_times   n + 1 finite, strictly increasing times [s], n >= 1
/// \param values       n + 1 finite values at those times [unit]
/// \param start_slope  Derivative at t_0 [unit/s]
/// \param end_slope    Derivative at t_n [unit/s]
/// \throws std::invalid_argument on fewer than two knots, mismatched sizes, non-finite input or
///         knots that do not increase
PiecewiseCubic fitClampedCubicSpline(const std::vector<double>& knot_times,
                                     const std::vector<double>& values, double start_slope = 0.0,
                                     double end_slope = 0.0);

}  // namespace diff_drive_nav
