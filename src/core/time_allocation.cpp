#include "diff_drive_nav/core/time_allocation.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "diff_drive_nav/core/robot_params.h"

namespace diff_drive_nav
{
namespace
{
/// A change of one segment's duration reaches the knot slopes k knots away attenuated by about
/// (2 - sqrt(3))^k ~ 0.27^k (the decay of the tridiagonal system's inverse), below 1e-6 at
/// k = 12: farther segments keep their measured peaks while stretching. The final check over
/// every segment does not rely on this.
constexpr std::size_t kInfluenceRadius = 12;
/// A stretching round re-measures a changed segment's neighbours up to kMeasureRadius segments
/// away (its stretch moves their peaks by less than ~1e-3 farther out; the check of the whole
/// spline after the rounds catches what that misses).
constexpr std::size_t kMeasureRadius = 5;
/// Segments on either side of an offending one that are slowed down with it.
constexpr std::size_t kStretchRadius = 1;
/// Rounds a segment may offend before its stretch is escalated: then its neighbourhood is
/// slowed down by its full ratio, with a radius that doubles every round it offends again, up to
/// 2^kMaxEscalation segments.
constexpr int kEscalateAfter = 2;
/// Sample intervals of a segment's limit ratios in a stretching round.
constexpr int kRoundSamples = 8;
/// Pieces of a segment's refined bounds (the bounds' excess shrinks with the square of the
/// piece length) before the exact root search.
constexpr int kFinePieces = 8;
/// Checks of the whole spline (exact where the bounds leave it open) between stretching rounds.
constexpr std::size_t kMaxStretchChecks = 8;
/// Largest stretch of one segment in one round: a segment much slower than its neighbours
/// bends the spline there (it overshoots into a loop whose yaw rate grows with the stretch),
/// so large ratios are taken in steps.
constexpr double kMaxRoundStretch = 1.3;
constexpr int kMaxEscalation = 1;
/// The escalations of the further tries (a radius of up to 2^2 and 2^3 segments slowed down
/// together), made when the first try takes more than kRetryAfter times its speed profile: next
/// to a sharp corner whose edges hold knots close to it (a short first edge from rest, the corner
/// check's splits, which halve an edge towards its corner), the segments around the corner push
/// each other, and a neighbourhood of 2 segments kept growing round after round into thousands
/// of seconds, which only the final uniform scaling of the whole plan took back (a plan of 1.8 m
/// with a 1 cm first edge, a 90 degree turn and six splits: 143 s, 13 s with these tries). On
/// other plans the narrow radius is faster, and which of the wider ones is best varies, so the
/// fastest of the tries is kept.
constexpr std::array<int, 2> kWideEscalations = {2, 3};
constexpr double kRetryAfter = 2.0;
/// Iterations of the safeguarded Newton search for one root (bisection halves the bracket at
/// least every other step, so this is more than double precision needs).
constexpr int kMaxRootIterations = 100;
/// A root's bracket is refined down to this fraction of the segment's duration: the peak of a
/// smooth function found that close to its extremum is exact to ~1e-18 of its curvature.
constexpr double kRootTolerance = 1e-9;
/// Bisection steps of cubicTime(): 2^-20 of the bracket.
constexpr int kCubicTimeSteps = 20;
/// Step 5 tunes the segments that start within this many acceleration ramps
/// (max_linear_speed^2 / (2 max_acceleration)) of the plan's start or end, where the trajectory
/// starts from and comes to rest.
constexpr double kTunedRamps = 2.0;
/// Relative changes of one segment's duration step 5 tries, largest first, each in two sweeps.
constexpr std::array<double, 6> kTuningSteps = {0.2, 0.1, 0.05, 0.02, 0.01, 0.005};
constexpr int kTuningSweeps = 2;
/// Step 5 runs only when the tuned segments hold at least this share of the trajectory's time:
/// its global fit and check cost about as much as step 3's, while what it can gain is part of
/// the tuned segments' time (on 10^5 waypoints it took 45 % more CPU time for 1.5 s of 3.3e5 s).
constexpr double kMinTunedShare = 0.05;
/// Segments from the start that matchStartAcceleration() checks before the whole trajectory.
constexpr std::size_t kLeadingSegments = 6;

/// A polynomial of degree <= 5 in local time: c[k] is the coefficient of s^k.
struct Polynomial
{
  std::array<double, 6> c{};
  int degree = 0;

  double operator()(double s) const
  {
    double value = 0.0;
    for (int k = degree; k >= 0; --k)
      value = value * s + c[static_cast<std::size_t>(k)];
    return value;
  }
  Polynomial derivative() const
  {
    Polynomial d;
    d.degree = std::max(0, degree - 1);
    for (int k = 1; k <= degree; ++k)
      d.c[static_cast<std::size_t>(k - 1)] = k * c[static_cast<std::size_t>(k)];
    return d;
  }
};

/// Points of an interval, at most degree + 2 of them: the roots found plus the ends.
struct Roots
{
  std::array<double, 8> s{};
  std::size_t count = 0;
  void push(double value) { s[count++] = value; }
};

/// The root of p in [low, high], where p(low) and p(high) have opposite signs: Newton steps,
/// replaced by bisection whenever they leave the bracket.
double bracketedRoot(const Polynomial& p, const Polynomial& slope, double low, double high,
                     double tolerance)
{
  const bool rising = p(low) < 0.0;
  double x = 0.5 * (low + high);
  for (int iteration = 0; iteration < kMaxRootIterations; ++iteration)
  {
    const double value = p(x);
    if (value == 0.0)
      return x;
    if ((value < 0.0) == rising)
      low = x;
    else
      high = x;
    const double derivative = slope(x);
    double next = derivative != 0.0 ? x - value / derivative : low - 1.0;
    if (!(next > low && next < high))
      next = 0.5 * (low + high);
    // A Newton step this small leaves an error of about its square; a bisection step this
    // small leaves at most its length.
    if (std::abs(next - x) <= tolerance || high - low <= tolerance)
      return next;
    x = next;
  }
  return x;
}

/// Every point of (low, high) where p changes sign, in increasing order. The roots of p' (found
/// the same way, down to a quadratic) cut the interval into pieces where p is monotonic, so
/// each piece holds at most one sign change; the search is exact up to rounding.
void signChanges(const Polynomial& p, double low, double high, Roots& roots, double tolerance)
{
  int degree = p.degree;
  while (degree > 0 && p.c[static_cast<std::size_t>(degree)] == 0.0)
    --degree;
  if (degree == 0)
    return;
  Polynomial q = p;
  q.degree = degree;
  Roots cuts;
  cuts.push(low);
  if (degree >= 2)
    signChanges(q.derivative(), low, high, cuts, tolerance);
  cuts.push(high);
  const Polynomial slope = q.derivative();
  for (std::size_t k = 0; k + 1 < cuts.count; ++k)
  {
    const double a = cuts.s[k], b = cuts.s[k + 1];
    const double pa = q(a), pb = q(b);
    if (pa == 0.0 && k > 0)
      roots.push(a);
    else if ((pa < 0.0) != (pb < 0.0) && pb != 0.0)
      roots.push(bracketedRoot(q, slope, a, b, tolerance));
  }
}

double cross(double ax, double ay, double bx, double by)
{
  return ax * by - ay * bx;
}

/// |v|^2 of a segment, a quartic: per axis (3 a s^2 + 2 b s + c)^2.
Polynomial speedSquared(const CubicSegment& x, const CubicSegment& y)
{
  Polynomial d;
  d.degree = 4;
  d.c[4] = 9.0 * (x.a * x.a + y.a * y.a);
  d.c[3] = 12.0 * (x.a * x.b + y.a * y.b);
  d.c[2] = 4.0 * (x.b * x.b + y.b * y.b) + 6.0 * (x.a * x.c + y.a * y.c);
  d.c[1] = 4.0 * (x.b * x.c + y.b * y.c);
  d.c[0] = x.c * x.c + y.c * y.c;
  return d;
}

/// Exact peak speed of a segment: |v|^2 peaks at an end or where its derivative changes sign.
/// Exact peak and lowest speed of a segment: |v|^2 has its extrema at the ends or where its
/// derivative changes sign.
void speedRange(const Polynomial& speed_squared, double duration, double& peak, double& lowest)
{
  double high = std::max(speed_squared(0.0), speed_squared(duration));
  double low = std::min(speed_squared(0.0), speed_squared(duration));
  Roots roots;
  signChanges(speed_squared.derivative(), 0.0, duration, roots, kRootTolerance * duration);
  for (std::size_t k = 0; k < roots.count; ++k)
  {
    high = std::max(high, speed_squared(roots.s[k]));
    low = std::min(low, speed_squared(roots.s[k]));
  }
  peak = std::sqrt(std::max(0.0, high));
  lowest = std::sqrt(std::max(0.0, low));
}

/// Exact peak |omega_r| of a segment. omega_r = N / D with N = cross(v, a), a quadratic
/// (-6 cross(A, B) s^2 + 6 cross(C, A) s + 2 cross(C, B) for the coefficient vectors A, B, C of
/// s^3, s^2, s), and D = |v|^2, a quartic; between the ends it peaks where
/// (N / D)' = (N' D - N D') / D^2 changes sign, i.e. at a sign change of a quintic. Where the
/// speed is below kRestSpeed the value comes from evaluateInSegment (the limit at rest).
/// at_rest(s): the yaw rate at local time s where the speed is below kRestSpeed.
template <typename AtRest>
double peakYawRate(const CubicSegment& x, const CubicSegment& y, const Polynomial& d,
                   double duration, const AtRest& at_rest)
{
  Polynomial n;
  n.degree = 2;
  n.c[2] = -6.0 * cross(x.a, y.a, x.b, y.b);
  n.c[1] = 6.0 * cross(x.c, y.c, x.a, y.a);
  n.c[0] = 2.0 * cross(x.c, y.c, x.b, y.b);
  const Polynomial dn = n.derivative(), dd = d.derivative();
  Polynomial numerator;  // N' D - N D'
  numerator.degree = 5;
  for (int j = 0; j <= dn.degree; ++j)
    for (int k = 0; k <= d.degree; ++k)
      numerator.c[static_cast<std::size_t>(j + k)] +=
          dn.c[static_cast<std::size_t>(j)] * d.c[static_cast<std::size_t>(k)];
  for (int j = 0; j <= n.degree; ++j)
    for (int k = 0; k <= dd.degree; ++k)
      numerator.c[static_cast<std::size_t>(j + k)] -=
          n.c[static_cast<std::size_t>(j)] * dd.c[static_cast<std::size_t>(k)];

  auto yaw_rate = [&](double s)
  {
    const double speed_squared = d(s);
    if (speed_squared >= kRestSpeed * kRestSpeed)
      return std::abs(n(s) / speed_squared);
    return std::abs(at_rest(s));
  };
  double peak = std::max(yaw_rate(0.0), yaw_rate(duration));
  Roots roots;
  signChanges(numerator, 0.0, duration, roots, kRootTolerance * duration);
  for (std::size_t k = 0; k < roots.count; ++k)
    peak = std::max(peak, yaw_rate(roots.s[k]));
  return peak;
}

/// Shortest time over a straight piece of length [m] from speed u0 to u1 [m/s] with |dv/dt| <=
/// acceleration and speed <= cap (accelerate, cruise, brake); the end speeds are reachable
/// from each other (the profile's passes make them so).
double profileTime(double length, double u0, double u1, double acceleration, double cap)
{
  const double peak =
      std::min(cap, std::sqrt(std::max(0.0, acceleration * length + 0.5 * (u0 * u0 + u1 * u1))));
  const double ramps = (2.0 * peak * peak - u0 * u0 - u1 * u1) / (2.0 * acceleration);
  const double cruise = std::max(0.0, length - ramps) / peak;
  return (std::max(0.0, peak - u0) + std::max(0.0, peak - u1)) / acceleration + cruise;
}
/// Squared distance from the origin to the triangle (p0, p1, p2) [m^2/s^2]; 0 when it holds
/// the origin (squared: the yaw-rate bound divides by it, so no square root is needed).
double squaredDistanceToTriangle(const Eigen::Vector2d& p0, const Eigen::Vector2d& p1,
                                 const Eigen::Vector2d& p2)
{
  auto side = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b)
  { return a.x() * b.y() - a.y() * b.x(); };  // > 0: the origin is left of a -> b
  const double s0 = side(p0, p1), s1 = side(p1, p2), s2 = side(p2, p0);
  if ((s0 >= 0.0 && s1 >= 0.0 && s2 >= 0.0) || (s0 <= 0.0 && s1 <= 0.0 && s2 <= 0.0))
    return 0.0;
  auto to_edge = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b)
  {
    const Eigen::Vector2d edge = b - a;
    const double squared = edge.squaredNorm();
    const double along = squared > 0.0 ? std::clamp(-a.dot(edge) / squared, 0.0, 1.0) : 0.0;
    return (a + along * edge).squaredNorm();
  };
  return std::min({to_edge(p0, p1), to_edge(p1, p2), to_edge(p2, p0)});
}

/// Bounds of one segment's requiredStretch() without a root search, from its cubics x, y over
/// [0, h]. The velocity is a quadratic Bezier curve in local time; split at h / 2 (de Casteljau),
/// each half lies in the triangle of its control points, so |v| is at most their largest norm
/// and at least the triangle's distance from the origin. The yaw rate is N / |v|^2 with
/// N = cross(v, a) a quadratic, whose largest |N| on each half is exact (its ends and vertex):
/// |omega_r| <= max |N| / min |v|^2 per half. The acceleration is affine, exact at the ends.
/// The lower bound is the ratio of the values at five points of the segment.
struct StretchBounds
{
  double lower = 0.0;
  double upper = 0.0;
};

/// Largest |q(s)| of a quadratic q = c2 s^2 + c1 s + c0 over [s0, s1].
double quadraticPeak(double c2, double c1, double c0, double s0, double s1)
{
  auto q = [&](double s) { return (c2 * s + c1) * s + c0; };
  double peak = std::max(std::abs(q(s0)), std::abs(q(s1)));
  if (c2 != 0.0)
  {
    const double vertex = -c1 / (2.0 * c2);
    if (vertex > s0 && vertex < s1)
      peak = std::max(peak, std::abs(q(vertex)));
  }
  return peak;
}

StretchBounds stretchBounds(const CubicSegment& x, const CubicSegment& y, double h,
                            const TrajectoryLimits& limits, int pieces = 2)
{
  const double ax0 = x.secondDerivative(0.0), ay0 = y.secondDerivative(0.0),
               ax1 = x.secondDerivative(h), ay1 = y.secondDerivative(h);
  const double acceleration = std::sqrt(std::max(ax0 * ax0 + ay0 * ay0, ax1 * ax1 + ay1 * ay1));
  // N(s) = cross(v, a) = n2 s^2 + n1 s + n0 (see peakYawRate).
  const double n2 = -6.0 * cross(x.a, y.a, x.b, y.b), n1 = 6.0 * cross(x.c, y.c, x.a, y.a),
               n0 = 2.0 * cross(x.c, y.c, x.b, y.b);
  const double step = h / pieces;
  double speed_upper = 0.0, yaw_upper = 0.0, speed_lower = 0.0, yaw_lower = 0.0;
  Eigen::Vector2d start(x.c, y.c);
  auto sample = [&](double s, const Eigen::Vector2d& v)
  {
    const double squared = v.squaredNorm();
    speed_lower = std::max(speed_lower, squared);
    if (squared >= kRestSpeed * kRestSpeed)
      yaw_lower = std::max(yaw_lower, std::abs((n2 * s + n1) * s + n0) / squared);
  };
  sample(0.0, start);
  for (int piece = 0; piece < pieces; ++piece)
  {
    // The velocity over [s0, s1] is the quadratic Bezier curve of v(s0), v(s0) + v'(s0) step / 2,
    // v(s1); its middle is sampled too.
    const double s0 = step * piece, s1 = piece + 1 == pieces ? h : s0 + step;
    const Eigen::Vector2d control =
        start + 0.5 * step * Eigen::Vector2d(x.secondDerivative(s0), y.secondDerivative(s0));
    const Eigen::Vector2d end(x.firstDerivative(s1), y.firstDerivative(s1));
    speed_upper =
        std::max({speed_upper, start.squaredNorm(), control.squaredNorm(), end.squaredNorm()});
    const double lowest_squared = squaredDistanceToTriangle(start, control, end);
    yaw_upper = lowest_squared < kRestSpeed * kRestSpeed
                    ? std::numeric_limits<double>::infinity()
                    : std::max(yaw_upper, quadraticPeak(n2, n1, n0, s0, s1) / lowest_squared);
    sample(0.5 * (s0 + s1), 0.25 * (start + end) + 0.5 * control);
    sample(s1, end);
    start = end;
  }
  const double acceleration_ratio = std::sqrt(acceleration / limits.max_acceleration);
  StretchBounds bounds;
  bounds.lower = std::max({std::sqrt(speed_lower) / limits.max_linear_speed,
                           yaw_lower / limits.max_angular_speed, acceleration_ratio});
  bounds.upper = std::max({std::sqrt(speed_upper) / limits.max_linear_speed,
                           yaw_upper / limits.max_angular_speed, acceleration_ratio});
  bounds.upper = std::max(bounds.upper, bounds.lower);
  return bounds;
}

/// The exact peaks of one segment, cubics x, y over [0, h] (see the file comment); at_rest(s)
/// as in peakYawRate.
template <typename AtRest>
MotionPeaks peaksOf(const CubicSegment& x, const CubicSegment& y, double h, const AtRest& at_rest)
{
  const Polynomial speed_squared = speedSquared(x, y);
  MotionPeaks peaks;
  double lowest_speed = 0.0;
  speedRange(speed_squared, h, peaks.linear_speed, lowest_speed);
  peaks.acceleration = std::max(std::hypot(x.secondDerivative(0.0), y.secondDerivative(0.0)),
                                std::hypot(x.secondDerivative(h), y.secondDerivative(h)));
  peaks.angular_speed = peakYawRate(x, y, speed_squared, h, at_rest);
  return peaks;
}

/// The exact requiredStretch() of one segment (segmentPeaks on a trajectory of that segment,
/// built only where a point at rest needs its limit of the yaw rate).
double exactStretch(const CubicSegment& x, const CubicSegment& y, double h,
                    const TrajectoryLimits& limits)
{
  auto at_rest = [&](double s)
  {
    const SplineTrajectory one(PiecewiseCubic({0.0, h}, {x}), PiecewiseCubic({0.0, h}, {y}), 0.0);
    return one.evaluateInSegment(0, s).angular_speed;
  };
  return requiredStretch(peaksOf(x, y, h, at_rest), limits);
}

/// requiredStretch() of one segment as far as the comparison with threshold needs it: the
/// cheap bounds decide when the threshold is outside them (the lower bound is returned when it
/// is above, which is what a stretch needs: a guess that never overshoots), else the exact
/// value.
double stretchAgainst(const CubicSegment& x, const CubicSegment& y, double h,
                      const TrajectoryLimits& limits, double threshold, bool* is_exact = nullptr)
{
  StretchBounds bounds = stretchBounds(x, y, h, limits);
  if (bounds.upper > threshold && bounds.lower <= threshold)
    bounds = stretchBounds(x, y, h, limits, kFinePieces);  // 16x tighter, still no roots
  if (is_exact)
    *is_exact = false;
  if (bounds.upper <= threshold)
    return bounds.upper;
  if (bounds.lower > threshold)
    return bounds.lower;
  if (is_exact)
    *is_exact = true;
  return exactStretch(x, y, h, limits);
}

/// The largest limit ratio at kRoundSamples + 1 points of a segment: at most its exact
/// requiredStretch(), and close to it but for a narrow peak between the points. The stretching
/// rounds steer by it; the checks of the whole spline between them (stretchAgainst) are exact.
double sampledStretch(const CubicSegment& x, const CubicSegment& y, double h,
                      const TrajectoryLimits& limits)
{
  // N(s) = cross(v, a) (see peakYawRate).
  const double n2 = -6.0 * cross(x.a, y.a, x.b, y.b), n1 = 6.0 * cross(x.c, y.c, x.a, y.a),
               n0 = 2.0 * cross(x.c, y.c, x.b, y.b);
  double speed = 0.0, yaw = 0.0, acceleration = 0.0;
  for (int k = 0; k <= kRoundSamples; ++k)
  {
    const double s = h * k / kRoundSamples;
    const double vx = x.firstDerivative(s), vy = y.firstDerivative(s);
    const double squared = vx * vx + vy * vy;
    speed = std::max(speed, squared);
    if (squared >= kRestSpeed * kRestSpeed)
      yaw = std::max(yaw, std::abs((n2 * s + n1) * s + n0) / squared);
  }
  for (double s : {0.0, h})
  {
    const double ax = x.secondDerivative(s), ay = y.secondDerivative(s);
    acceleration = std::max(acceleration, ax * ax + ay * ay);
  }
  return std::max({std::sqrt(speed) / limits.max_linear_speed, yaw / limits.max_angular_speed,
                   std::sqrt(std::sqrt(acceleration) / limits.max_acceleration)});
}

/// The exact requiredStretch() of a whole trajectory whenever it is above 1, else a value <= 1
/// (every segment's upper bound is then <= 1). Exact roots only for the segments whose upper
/// bound is above both 1 and the largest lower bound: the others cannot hold the maximum.
double trajectoryStretch(const SplineTrajectory& trajectory, const TrajectoryLimits& limits)
{
  const std::vector<CubicSegment>& xs = trajectory.x().segments();
  const std::vector<CubicSegment>& ys = trajectory.y().segments();
  const std::vector<double>& knots = trajectory.knotTimes();
  std::vector<StretchBounds> bounds(xs.size());
  double stretch = 0.0, upper = 0.0;
  for (std::size_t i = 0; i < xs.size(); ++i)
  {
    bounds[i] = stretchBounds(xs[i], ys[i], knots[i + 1] - knots[i], limits);
    stretch = std::max(stretch, bounds[i].lower);
    upper = std::max(upper, bounds[i].upper);
  }
  if (upper <= 1.0)
    return upper;
  for (std::size_t i = 0; i < xs.size(); ++i)
    if (bounds[i].upper > std::max(1.0, stretch))
      stretch = std::max(stretch, exactStretch(xs[i], ys[i], knots[i + 1] - knots[i], limits));
  return stretch;
}

/// A spline under construction: the segment durations and each axis' cubics, refitted in
/// windows. A change of one segment's duration reaches the knot slopes k knots away attenuated
/// by about (2 - sqrt(3))^k, so a window of kInfluenceRadius knots either side, with the slopes
/// at its ends kept, is the global spline to ~1e-7 of the change: the stretching rounds refit
/// only the windows around stretched segments, O(changed segments) each instead of O(n). The
/// result is always refitted globally (fitWithDurations) and checked whole.
class WorkingSpline
{
public:
  WorkingSpline(const std::vector<Eigen::Vector2d>& waypoints, std::vector<double> durations,
                const Eigen::Vector2d& start_velocity)
      : waypoints_(waypoints), durations_(std::move(durations)), start_velocity_(start_velocity)
  {
    x_.resize(durations_.size());
    y_.resize(durations_.size());
    refit(0, durations_.size());
  }
  /// The same state from a global fit with these durations (no refit).
  WorkingSpline(const std::vector<Eigen::Vector2d>& waypoints, std::vector<double> durations,
                const Eigen::Vector2d& start_velocity, const SplineTrajectory& fitted)
      : waypoints_(waypoints),
        durations_(std::move(durations)),
        start_velocity_(start_velocity),
        x_(fitted.x().segments()),
        y_(fitted.y().segments())
  {
  }
  std::size_t size() const { return durations_.size(); }
  std::vector<double>& durations() { return durations_; }
  std::vector<CubicSegment>& xSegments() { return x_; }
  std::vector<CubicSegment>& ySegments() { return y_; }
  double stretchAgainst(std::size_t i, const TrajectoryLimits& limits, double threshold) const
  {
    return diff_drive_nav::stretchAgainst(x_[i], y_[i], durations_[i], limits, threshold);
  }
  double sampledStretch(std::size_t i, const TrajectoryLimits& limits) const
  {
    return diff_drive_nav::sampledStretch(x_[i], y_[i], durations_[i], limits);
  }
  /// Refits knots first..last (segments first..last - 1), keeping the slopes at both ends
  /// (the start velocity at knot 0, rest at the last knot).
  void refit(std::size_t first, std::size_t last)
  {
    const std::size_t count = last - first;
    times_.assign(count + 1, 0.0);
    xs_.resize(count + 1);
    ys_.resize(count + 1);
    for (std::size_t k = 0; k <= count; ++k)
    {
      if (k > 0)
        times_[k] = times_[k - 1] + durations_[first + k - 1];
      xs_[k] = waypoints_[first + k].x();
      ys_[k] = waypoints_[first + k].y();
    }
    const bool at_start = first == 0, at_end = last == durations_.size();
    const PiecewiseCubic x = fitClampedCubicSpline(
        times_, xs_, at_start ? start_velocity_.x() : x_[first].c, at_end ? 0.0 : x_[last].c);
    const PiecewiseCubic y = fitClampedCubicSpline(
        times_, ys_, at_start ? start_velocity_.y() : y_[first].c, at_end ? 0.0 : y_[last].c);
    std::copy(x.segments().begin(), x.segments().end(),
              x_.begin() + static_cast<std::ptrdiff_t>(first));
    std::copy(y.segments().begin(), y.segments().end(),
              y_.begin() + static_cast<std::ptrdiff_t>(first));
  }

private:
  const std::vector<Eigen::Vector2d>& waypoints_;
  std::vector<double> durations_;
  Eigen::Vector2d start_velocity_;
  std::vector<CubicSegment> x_, y_;
  std::vector<double> times_, xs_, ys_;  // scratch of refit()
};

/// The spline through the waypoints with these segment durations, starting with start_velocity
/// and ending at rest.
SplineTrajectory fitWithDurations(const std::vector<Eigen::Vector2d>& waypoints,
                                  const std::vector<double>& durations, double final_heading,
                                  const Eigen::Vector2d& start_velocity)
{
  std::vector<double> knot_times(durations.size() + 1, 0.0);
  for (std::size_t i = 0; i < durations.size(); ++i)
    knot_times[i + 1] = knot_times[i] + durations[i];
  std::vector<double> xs(waypoints.size()), ys(waypoints.size());
  for (std::size_t i = 0; i < waypoints.size(); ++i)
  {
    xs[i] = waypoints[i].x();
    ys[i] = waypoints[i].y();
  }
  return SplineTrajectory(fitClampedCubicSpline(knot_times, xs, start_velocity.x(), 0.0),
                          fitClampedCubicSpline(knot_times, ys, start_velocity.y(), 0.0),
                          final_heading);
}

/// Shortest duration [s] of one cubic (a Hermite segment along a straight piece of length [m]
/// from speed u0 to u1 [m/s]) whose speed stays below cap, by bisection: a single cubic cannot
/// accelerate, cruise and brake, so on a long piece between slow corners this bounds the time,
/// not profileTime. (Its accelerations are left to the stretching: the spline chooses its own
/// knot slopes, and with the profile's as hard end conditions a short ramp would look
/// infeasible.)
double cubicTime(double length, double u0, double u1, double cap)
{
  auto feasible = [&](double h)
  {
    // Speed in normalised time tau: u0 + B tau + A tau^2 with the mean speed m = length / h.
    const double m = length / h;
    const double a = 3.0 * (u0 + u1) - 6.0 * m, b = 6.0 * m - 4.0 * u0 - 2.0 * u1;
    double peak = std::max(u0, u1);
    if (a < 0.0 && -b / (2.0 * a) > 0.0 && -b / (2.0 * a) < 1.0)
      peak = std::max(peak, u0 - b * b / (4.0 * a));
    return peak <= cap;
  };
  double low = length / cap, high = 2.0 * low;
  for (int k = 0; k < 60 && !feasible(high); ++k)
    low = high, high *= 2.0;
  for (int k = 0; k < kCubicTimeSteps; ++k)
  {
    const double middle = 0.5 * (low + high);
    (feasible(middle) ? high : low) = middle;
  }
  return high;
}

/// Step 1 of the method: the durations of a speed profile along the polyline (see the header).
std::vector<double> profileDurations(const std::vector<Eigen::Vector2d>& waypoints,
                                     double start_speed, const TrajectoryLimits& limits)
{
  const std::size_t n = waypoints.size() - 1;
  std::vector<double> lengths(n);
  for (std::size_t i = 0; i < n; ++i)
    lengths[i] = (waypoints[i + 1] - waypoints[i]).norm();
  const double cap = kProfileSpeedFraction * limits.max_linear_speed;
  const double acceleration = kProfileAccelerationFraction * limits.max_acceleration;
  std::vector<double> speeds(n + 1, cap);
  speeds[0] = std::min(start_speed, limits.max_linear_speed);
  speeds[n] = 0.0;
  for (std::size_t i = 1; i < n; ++i)
  {
    // The spline rounds the corner over about the shorter neighbouring edge: curvature
    // ~ 2 sin(turn / 2) / length, and v^2 kappa <= a_max, v kappa <= omega_max there.
    const Eigen::Vector2d in = (waypoints[i] - waypoints[i - 1]) / lengths[i - 1];
    const Eigen::Vector2d out = (waypoints[i + 1] - waypoints[i]) / lengths[i];
    const double half_turn_sine = 0.5 * (out - in).norm();
    const double curvature = 2.0 * half_turn_sine / std::min(lengths[i - 1], lengths[i]);
    if (curvature > 0.0)
      speeds[i] = std::min(
          {speeds[i], limits.max_angular_speed / curvature, std::sqrt(acceleration / curvature)});
  }
  for (std::size_t i = 0; i < n; ++i)  // forward: accelerate at most `acceleration`
    speeds[i + 1] =
        std::min(speeds[i + 1], std::sqrt(speeds[i] * speeds[i] + 2.0 * acceleration * lengths[i]));
  for (std::size_t i = n - 1; i >= 1; --i)  // backward: brake at most `acceleration`
    speeds[i] = std::min(
        speeds[i], std::sqrt(speeds[i + 1] * speeds[i + 1] + 2.0 * acceleration * lengths[i]));
  std::vector<double> durations(n);
  for (std::size_t i = 0; i < n; ++i)
    durations[i] = std::max({lengths[i] / limits.max_linear_speed,
                             profileTime(lengths[i], speeds[i], speeds[i + 1], acceleration, cap),
                             cubicTime(lengths[i], speeds[i], speeds[i + 1], cap)});
  return durations;
}

/// Whether two cubics have the same derivatives (the limits do not depend on the offset d).
bool sameShape(const CubicSegment& p, const CubicSegment& q)
{
  return p.a == q.a && p.b == q.b && p.c == q.c;
}

/// Step 2 of the method: stretches the segments that break a limit.
SplineTrajectory stretchedLocally(const std::vector<Eigen::Vector2d>& waypoints,
                                  const std::vector<double>& initial_durations,
                                  double final_heading, const Eigen::Vector2d& start_velocity,
                                  const TrajectoryLimits& limits, double& stretch,
                                  int max_escalation = kMaxEscalation)
{
  const double threshold = 1.0 + kStretchTolerance;
  std::vector<double> durations = initial_durations;
  const std::size_t n = durations.size();
  std::vector<double> ratios(n), factors(n, 1.0);
  std::vector<int> times_stretched(n, 0);
  // Segments whose peak the samples of sampledStretch() missed once: measured exactly (where the
  // bounds leave it open) from then on.
  std::vector<bool> exact(n, false);
  std::vector<std::size_t> stretched, changed;
  // The last check's segments and results (see the check below).
  std::vector<CubicSegment> checked_x(n), checked_y(n);
  std::vector<double> checked_h(n, 0.0), checked_ratio(n, 0.0);
  std::vector<bool> is_exact(n, false);
  SplineTrajectory trajectory;
  std::size_t round = 0;
  for (std::size_t check = 0; check < kMaxStretchChecks; ++check)
  {
    WorkingSpline spline = check == 0
                               ? WorkingSpline(waypoints, durations, start_velocity)
                               : WorkingSpline(waypoints, durations, start_velocity, trajectory);
    auto measure = [&](std::size_t i)
    {
      ratios[i] =
          exact[i] ? spline.stretchAgainst(i, limits, threshold) : spline.sampledStretch(i, limits);
    };
    if (check == 0)
      for (std::size_t i = 0; i < n; ++i)
        measure(i);
    for (; round < kMaxStretchRounds; ++round)
    {
      stretched.clear();
      for (std::size_t i = 0; i < n; ++i)
        if (ratios[i] > threshold)
          stretched.push_back(i);
      if (stretched.empty())
        break;
      // Each offending segment is slowed down by its ratio and its neighbours by the square
      // root of it: scaled (nearly) together, the segments around it keep the shape of the
      // curve there, as a uniform scaling would, so the ratio is about what they need, while
      // slowing the neighbours less keeps a ramp's overshoot from spreading. A segment still
      // offending after kEscalateAfter rounds (its neighbours push it) slows a wider
      // neighbourhood by its full ratio: locally the uniform scaling that always works.
      changed.clear();
      for (std::size_t i : stretched)
      {
        const double stretch = std::min(ratios[i], kMaxRoundStretch);
        const int times = ++times_stretched[i];
        const bool escalate = times > kEscalateAfter;
        const std::size_t radius =
            escalate ? kStretchRadius << std::min(times - kEscalateAfter, max_escalation)
                     : kStretchRadius;
        const std::size_t first = i > radius ? i - radius : 0;
        const std::size_t last = std::min(n - 1, i + radius);
        for (std::size_t j = first; j <= last; ++j)
        {
          if (factors[j] == 1.0)
            changed.push_back(j);
          factors[j] = std::max(factors[j], j == i || escalate ? stretch : std::sqrt(stretch));
        }
      }
      std::sort(changed.begin(), changed.end());
      for (std::size_t j : changed)
      {
        spline.durations()[j] *= factors[j];
        factors[j] = 1.0;
      }
      // Refit the windows around the changed segments (merged where they meet) and re-measure
      // the segments near the changed ones.
      std::size_t k = 0;
      while (k < changed.size())
      {
        const std::size_t low = changed[k];
        std::size_t high = changed[k];
        while (++k < changed.size() && changed[k] <= high + 2 * kInfluenceRadius + 1)
          high = changed[k];
        spline.refit(low > kInfluenceRadius ? low - kInfluenceRadius : 0,
                     std::min(n, high + 1 + kInfluenceRadius));
        for (std::size_t i = low > kMeasureRadius ? low - kMeasureRadius : 0;
             i < std::min(n, high + 1 + kMeasureRadius); ++i)
          measure(i);
      }
    }
    durations = spline.durations();
    // The check: the global spline, each segment exactly where its bounds leave it open.
    trajectory = fitWithDurations(waypoints, durations, final_heading, start_velocity);
    const std::vector<CubicSegment>& xs = trajectory.x().segments();
    const std::vector<CubicSegment>& ys = trajectory.y().segments();
    bool within = true;
    for (std::size_t i = 0; i < n; ++i)
    {
      // A segment whose cubics and duration are bit for bit those of the last check has the
      // same ratio: a change reaches the coefficients only ~30 knots away before it is lost
      // in the rounding, so after the first check most segments are measured once.
      if (check > 0 && sameShape(checked_x[i], xs[i]) && sameShape(checked_y[i], ys[i]) &&
          checked_h[i] == durations[i])
      {
        ratios[i] = checked_ratio[i];
      }
      else
      {
        bool exact_value = false;
        ratios[i] = stretchAgainst(xs[i], ys[i], durations[i], limits, threshold, &exact_value);
        is_exact[i] = exact_value;
        checked_ratio[i] = ratios[i];
        checked_x[i] = xs[i];
        checked_y[i] = ys[i];
        checked_h[i] = durations[i];
      }
      if (ratios[i] > threshold)
      {
        within = false;
        exact[i] = true;
      }
    }
    if (within)
    {
      // Every ratio is within threshold: the exact largest one, for the final scaling. An
      // upper bound below the largest value so far cannot hold the maximum.
      stretch = 0.0;
      for (std::size_t i = 0; i < n; ++i)
        if (is_exact[i])
          stretch = std::max(stretch, ratios[i]);
      for (std::size_t i = 0; i < n; ++i)
        if (!is_exact[i] && ratios[i] > std::max(1.0, stretch))
          stretch = std::max(stretch, exactStretch(xs[i], ys[i], durations[i], limits));
      return trajectory;
    }
    if (round >= kMaxStretchRounds)
      break;
  }
  stretch = trajectoryStretch(trajectory, limits);
  return trajectory;
}

/// Step 3 of the method: the same rest-to-rest spline slowed down uniformly until every limit
/// holds (unchanged when they already do).
/// The spline through the scaled knot times is x(t / stretch) (the clamped spline is unique
/// and its zero end slopes stay zero), so its cubics are the old ones in the slower time:
/// no refit.
SplineTrajectory scaledToLimits(const SplineTrajectory& trajectory, double stretch)
{
  if (stretch <= 1.0)
    return trajectory;
  std::vector<double> knot_times = trajectory.knotTimes();
  for (double& time : knot_times)
    time *= stretch;
  auto slower = [&](const PiecewiseCubic& axis)
  {
    std::vector<CubicSegment> segments = axis.segments();
    const double inverse = 1.0 / stretch;
    for (CubicSegment& segment : segments)
    {
      segment.a *= inverse * inverse * inverse;
      segment.b *= inverse * inverse;
      segment.c *= inverse;
    }
    return PiecewiseCubic(knot_times, std::move(segments));
  };
  return SplineTrajectory(slower(trajectory.x()), slower(trajectory.y()),
                          trajectory.finalHeading());
}

/// Step 5 of the method: the knot times next to the rest ends, tuned one at a time. Steps 1-3
/// only ever stretch, and there the speed profile's reduced acceleration and the final uniform
/// scaling leave segments below their limits; a short plan is mostly such ramps (a straight
/// 1 m plan took 1.05 x its bound). Each segment within kTunedRamps ramps of a rest end is
/// shortened or lengthened by each of kTuningSteps, and a change is kept when it lowers the
/// duration the final uniform scaling would give: the total times the largest exact ratio of
/// the segments near the tuned ones (every other segment is within its limits already). A trial
/// refits only the window around the segment, so the step is O(1) per plan plus one global fit
/// and check, made only when the tuned segments hold kMinTunedShare of the time. The result is
/// the global spline, scaled exactly to the limits as in step 3, and returned only when it is
/// faster.
SplineTrajectory tunedNearRest(const std::vector<Eigen::Vector2d>& waypoints,
                               const SplineTrajectory& trajectory, const TrajectoryLimits& limits)
{
  const std::size_t n = trajectory.segmentCount();
  const std::vector<double>& knots = trajectory.knotTimes();
  std::vector<double> durations(n), along(n + 1, 0.0);
  for (std::size_t i = 0; i < n; ++i)
  {
    durations[i] = knots[i + 1] - knots[i];
    along[i + 1] = along[i] + (waypoints[i + 1] - waypoints[i]).norm();
  }
  const double zone = kTunedRamps * limits.max_linear_speed * limits.max_linear_speed /
                      (2.0 * limits.max_acceleration);
  std::vector<std::size_t> tuned, measured;
  double tuned_time = 0.0;
  for (std::size_t i = 0; i < n; ++i)
    if (along[i] < zone || along[n] - along[i + 1] < zone)
    {
      tuned.push_back(i);
      tuned_time += durations[i];
    }
  if (tuned_time < kMinTunedShare * trajectory.duration())
    return trajectory;
  for (std::size_t i : tuned)
    for (std::size_t j = i > kMeasureRadius ? i - kMeasureRadius : 0;
         j < std::min(n, i + 1 + kMeasureRadius); ++j)
      if (measured.empty() || measured.back() < j)
        measured.push_back(j);
  WorkingSpline spline(waypoints, durations, Eigen::Vector2d::Zero(), trajectory);
  auto exact = [&](std::size_t i)
  {
    return exactStretch(spline.xSegments()[i], spline.ySegments()[i], spline.durations()[i],
                        limits);
  };
  std::vector<double> ratios(n, 1.0);
  for (std::size_t j : measured)
    ratios[j] = exact(j);
  auto scaledDuration = [&](double total)
  {
    double stretch = 1.0;
    for (std::size_t j : measured)
      stretch = std::max(stretch, ratios[j]);
    return total * stretch;
  };
  double total = trajectory.duration(), best = scaledDuration(total);
  std::vector<CubicSegment> saved_x, saved_y;
  std::vector<double> saved_ratios;
  bool changed = false;
  for (double step : kTuningSteps)
    for (int sweep = 0; sweep < kTuningSweeps; ++sweep)
      for (std::size_t i : tuned)
        for (double factor : {1.0 - step, 1.0 + step})
        {
          const std::size_t first = i > kInfluenceRadius ? i - kInfluenceRadius : 0;
          const std::size_t last = std::min(n, i + 1 + kInfluenceRadius);
          const std::size_t low = i > kMeasureRadius ? i - kMeasureRadius : 0;
          const std::size_t high = std::min(n, i + 1 + kMeasureRadius);
          const auto at = [](std::size_t k) { return static_cast<std::ptrdiff_t>(k); };
          saved_x.assign(spline.xSegments().begin() + at(first),
                         spline.xSegments().begin() + at(last));
          saved_y.assign(spline.ySegments().begin() + at(first),
                         spline.ySegments().begin() + at(last));
          saved_ratios.assign(ratios.begin() + at(low), ratios.begin() + at(high));
          const double change = spline.durations()[i] * (factor - 1.0);
          spline.durations()[i] += change;
          spline.refit(first, last);
          for (std::size_t j = low; j < high; ++j)
            ratios[j] = exact(j);
          const double candidate = scaledDuration(total + change);
          if (candidate < best)
          {
            best = candidate;
            total += change;
            changed = true;
            break;  // the other direction cannot help this segment at this step
          }
          spline.durations()[i] -= change;
          std::copy(saved_x.begin(), saved_x.end(), spline.xSegments().begin() + at(first));
          std::copy(saved_y.begin(), saved_y.end(), spline.ySegments().begin() + at(first));
          std::copy(saved_ratios.begin(), saved_ratios.end(), ratios.begin() + at(low));
        }
  if (!changed)
    return trajectory;
  const SplineTrajectory fitted = fitWithDurations(
      waypoints, spline.durations(), trajectory.finalHeading(), Eigen::Vector2d::Zero());
  const SplineTrajectory tuned_trajectory =
      scaledToLimits(fitted, trajectoryStretch(fitted, limits));
  return tuned_trajectory.duration() < trajectory.duration() ? tuned_trajectory : trajectory;
}

/// One axis of a hand-over spline with one free knot: base + value * response is the spline
/// through the trajectory's waypoints (the free knot at value), with the start slope and the
/// end slope of the trajectory; the start acceleration is affine in value.
struct FreeKnotAxis
{
  PiecewiseCubic base;      ///< the fit with the free knot at 0
  PiecewiseCubic response;  ///< the change per unit of the free knot (0 at the other knots)
  /// Whether the free knot moves the start acceleration at all.
  bool controlsStart() const { return response.segments()[0].b != 0.0; }
  /// The value of the free knot that starts with this acceleration.
  double valueFor(double acceleration) const
  {
    return (acceleration - 2.0 * base.segments()[0].b) / (2.0 * response.segments()[0].b);
  }
  PiecewiseCubic at(double value) const
  {
    std::vector<CubicSegment> segments = base.segments();
    for (std::size_t i = 0; i < segments.size(); ++i)
    {
      const CubicSegment& r = response.segments()[i];
      segments[i].a += value * r.a;
      segments[i].b += value * r.b;
      segments[i].c += value * r.c;
      segments[i].d += value * r.d;
    }
    return PiecewiseCubic(base.knotTimes(), std::move(segments));
  }
};

/// The axis of the trajectory with segments 0..segment lengthened by stretch (the later knot
/// times shifted) and a free knot at fraction of segment `segment`.
FreeKnotAxis freeKnotAxis(const PiecewiseCubic& axis, std::size_t segment, double fraction,
                          double stretch)
{
  const std::vector<CubicSegment>& segments = axis.segments();
  const std::vector<double>& knots = axis.knotTimes();
  const std::size_t n = segments.size();
  const double shift = knots[segment + 1] * (stretch - 1.0);
  std::vector<double> times = {0.0}, values = {segments[0].d};
  for (std::size_t k = 1; k <= n; ++k)
  {
    if (k == segment + 1)
    {
      times.push_back(stretch * (knots[segment] + fraction * (knots[k] - knots[segment])));
      values.push_back(0.0);
    }
    times.push_back(k <= segment ? stretch * knots[k] : knots[k] + shift);
    values.push_back(k < n ? segments[k].d : segments[n - 1].value(knots[n] - knots[n - 1]));
  }
  const double start_slope = segments[0].c;
  const double end_slope = segments[n - 1].firstDerivative(knots[n] - knots[n - 1]);
  std::vector<double> unit(values.size(), 0.0);
  unit[segment + 1] = 1.0;
  return {fitClampedCubicSpline(times, values, start_slope, end_slope),
          fitClampedCubicSpline(times, unit, 0.0, 0.0)};
}

/// trajectoryStretch() of the first `count` segments only.
double leadingStretch(const SplineTrajectory& trajectory, std::size_t count,
                      const TrajectoryLimits& limits)
{
  const std::vector<double>& knots = trajectory.knotTimes();
  double stretch = 0.0;
  for (std::size_t i = 0; i < std::min(count, trajectory.segmentCount()); ++i)
  {
    const CubicSegment& x = trajectory.x().segments()[i];
    const CubicSegment& y = trajectory.y().segments()[i];
    const double h = knots[i + 1] - knots[i];
    const StretchBounds bounds = stretchBounds(x, y, h, limits);
    if (bounds.upper > 1.0)
      stretch = std::max(stretch, exactStretch(x, y, h, limits));
    if (stretch > 1.0)
      return stretch;
  }
  return stretch;
}
}  // namespace

void TrajectoryLimits::validate() const
{
  requirePositive("max_linear_speed", max_linear_speed);
  requirePositive("max_angular_speed", max_angular_speed);
  requirePositive("max_acceleration", max_acceleration);
}

double requiredStretch(const MotionPeaks& peaks, const TrajectoryLimits& limits)
{
  return std::max({peaks.linear_speed / limits.max_linear_speed,
                   peaks.angular_speed / limits.max_angular_speed,
                   std::sqrt(peaks.acceleration / limits.max_acceleration)});
}

MotionPeaks segmentPeaks(const SplineTrajectory& trajectory, std::size_t i)
{
  const double h = trajectory.knotTimes()[i + 1] - trajectory.knotTimes()[i];
  return peaksOf(trajectory.x().segments()[i], trajectory.y().segments()[i], h,
                 [&](double s) { return trajectory.evaluateInSegment(i, s).angular_speed; });
}

MotionPeaks trajectoryPeaks(const SplineTrajectory& trajectory)
{
  MotionPeaks peaks;
  for (std::size_t i = 0; i < trajectory.segmentCount(); ++i)
  {
    const MotionPeaks segment = segmentPeaks(trajectory, i);
    peaks.linear_speed = std::max(peaks.linear_speed, segment.linear_speed);
    peaks.angular_speed = std::max(peaks.angular_speed, segment.angular_speed);
    peaks.acceleration = std::max(peaks.acceleration, segment.acceleration);
  }
  return peaks;
}

void requireUsableWaypoints(const std::vector<Eigen::Vector2d>& waypoints)
{
  if (waypoints.size() < 2)
    throw std::invalid_argument("a trajectory needs at least two waypoints, got " +
                                std::to_string(waypoints.size()));
  for (std::size_t i = 0; i < waypoints.size(); ++i)
  {
    if (!waypoints[i].allFinite())
      throw std::invalid_argument("waypoint " + std::to_string(i) + " is not finite");
    if (i > 0 && (waypoints[i] - waypoints[i - 1]).norm() < kMinWaypointSpacing)
      throw std::invalid_argument("waypoints " + std::to_string(i - 1) + " and " +
                                  std::to_string(i) + " coincide (a zero-length segment)");
  }
}

std::vector<Eigen::Vector2d> densifyWaypoints(const std::vector<Eigen::Vector2d>& waypoints,
                                              double max_spacing, double corner_length,
                                              bool from_rest)
{
  requirePositive("max_spacing", max_spacing);
  requireNonNegative("corner_length", corner_length);
  std::vector<Eigen::Vector2d> dense;
  if (waypoints.empty())
    return dense;
  dense.reserve(waypoints.size());
  dense.push_back(waypoints.front());
  const std::size_t last = waypoints.size() - 1;
  for (std::size_t i = 1; i <= last; ++i)
  {
    const Eigen::Vector2d from = waypoints[i - 1], edge = waypoints[i] - from;
    const double length = edge.norm();
    // Free of knots near an inner waypoint: the spline rounds the corner over this stretch.
    const double begin = i - 1 == 0 ? 0.0 : corner_length;
    const double end = i == last ? length : length - corner_length;
    if (end - begin > max_spacing * 1e-9 && length > 0.0)
    {
      const auto pieces =
          static_cast<std::size_t>(std::max(1.0, std::ceil((end - begin) / max_spacing - 1e-9)));
      const double piece = (end - begin) / static_cast<double>(pieces);
      // The first piece after a start from rest and the last before the goal, where the
      // trajectory accelerates and brakes, in kRestEndPieces.
      std::vector<double> cuts;
      for (std::size_t k = 0; k <= pieces; ++k)
      {
        const double at = begin + piece * static_cast<double>(k);
        const bool after_start = from_rest && i == 1 && k == 1;
        const bool before_goal = i == last && k == pieces && !(after_start && pieces == 1);
        if (after_start || before_goal)
          for (std::size_t j = 1; j < kRestEndPieces; ++j)
            cuts.push_back(at - piece +
                           piece * static_cast<double>(j) / static_cast<double>(kRestEndPieces));
        cuts.push_back(at);
      }
      for (double along : cuts)
        if ((along > 0.0 || begin > 0.0) && along < length * (1.0 - 1e-12))
          dense.push_back(from + (along / length) * edge);
    }
    dense.push_back(waypoints[i]);
  }
  return dense;
}

SplineTrajectory fitTimedTrajectory(const std::vector<Eigen::Vector2d>& waypoints,
                                    double final_heading, const TrajectoryLimits& limits,
                                    const Eigen::Vector2d& start_velocity)
{
  requireUsableWaypoints(waypoints);
  limits.validate();
  if (!start_velocity.allFinite())
    throw std::invalid_argument("start_velocity is not finite");
  if (start_velocity.norm() > limits.max_linear_speed * (1.0 + kStartSpeedTolerance))
    throw std::invalid_argument(
        "start_velocity: |v| = " + std::to_string(start_velocity.norm()) +
        " m/s is above max_linear_speed = " + std::to_string(limits.max_linear_speed) + " m/s");
  const bool from_rest = start_velocity.squaredNorm() == 0.0;
  const std::vector<double> durations = profileDurations(waypoints, start_velocity.norm(), limits);
  if (!from_rest)
  {
    // A start slope fixed in m/s does not scale with the times: the local stretching aims at
    // limits tightened by its tolerance, and its result is kept only when it meets the limits
    // exactly, else the trajectory starts at rest.
    TrajectoryLimits strict = limits;
    strict.max_linear_speed /= 1.0 + kStretchTolerance;
    strict.max_angular_speed /= 1.0 + kStretchTolerance;
    strict.max_acceleration /= (1.0 + kStretchTolerance) * (1.0 + kStretchTolerance);
    // Every ratio against the strict limits is (1 + kStretchTolerance) x the one against the
    // limits: the trajectory meets them when its exact strict stretch is within the tolerance.
    double stretch = 0.0;
    const SplineTrajectory moving =
        stretchedLocally(waypoints, durations, final_heading, start_velocity, strict, stretch);
    if (stretch <= 1.0 + kStretchTolerance)
      return moving;
    return fitTimedTrajectory(waypoints, final_heading, limits, Eigen::Vector2d::Zero());
  }
  double stretch = 0.0;
  const SplineTrajectory stretched =
      stretchedLocally(waypoints, durations, final_heading, start_velocity, limits, stretch);
  SplineTrajectory profiled = scaledToLimits(stretched, stretch);
  double profile_time = 0.0;
  for (double duration : durations)
    profile_time += duration;
  if (profiled.duration() > kRetryAfter * profile_time)
  {
    for (int escalation : kWideEscalations)
    {
      double wide_stretch = 0.0;
      const SplineTrajectory wide = stretchedLocally(
          waypoints, durations, final_heading, start_velocity, limits, wide_stretch, escalation);
      const SplineTrajectory scaled = scaledToLimits(wide, wide_stretch);
      if (scaled.duration() < profiled.duration())
        profiled = scaled;
    }
  }
  std::vector<double> lower_bounds(waypoints.size() - 1);
  for (std::size_t i = 0; i < lower_bounds.size(); ++i)
    lower_bounds[i] = (waypoints[i + 1] - waypoints[i]).norm() / limits.max_linear_speed;
  const SplineTrajectory unscaled =
      fitWithDurations(waypoints, lower_bounds, final_heading, start_velocity);
  // Step 4 scales by at least the worst sampled ratio (sampledStretch() is at most the exact
  // one): as soon as that cannot beat the profiled trajectory, the rest of the check is skipped
  // (on a long plan after a few segments).
  double sampled = 1.0;
  const std::vector<double>& knots = unscaled.knotTimes();
  for (std::size_t i = 0; i < unscaled.segmentCount(); ++i)
  {
    sampled =
        std::max(sampled, sampledStretch(unscaled.x().segments()[i], unscaled.y().segments()[i],
                                         knots[i + 1] - knots[i], limits));
    if (unscaled.duration() * sampled >= profiled.duration())
      return tunedNearRest(waypoints, profiled, limits);
  }
  const SplineTrajectory uniform = scaledToLimits(unscaled, trajectoryStretch(unscaled, limits));
  return tunedNearRest(waypoints, profiled.duration() <= uniform.duration() ? profiled : uniform,
                       limits);
}

StartAccelerationMatch matchStartAcceleration(
    const SplineTrajectory& trajectory, const Eigen::Vector2d& start_acceleration,
    const TrajectoryLimits& limits, const std::function<bool(const SplineTrajectory&)>& acceptable)
{
  if (trajectory.empty())
    throw std::invalid_argument("matchStartAcceleration: the trajectory is empty");
  limits.validate();
  if (!start_acceleration.allFinite())
    throw std::invalid_argument("start_acceleration is not finite");
  const Eigen::Vector2d own(2.0 * trajectory.x().segments()[0].b,
                            2.0 * trajectory.y().segments()[0].b);
  const Eigen::Vector2d step = start_acceleration - own;
  if (step.squaredNorm() == 0.0)
    return {trajectory, 1.0, 1.0};
  // The step along the start velocity (speeding up, slowing down) and across it (the
  // curvature), matched by shares of their own: at the speed limit the reference's speeding up
  // cannot continue, its curvature can.
  const Eigen::Vector2d start_velocity(trajectory.x().segments()[0].c,
                                       trajectory.y().segments()[0].c);
  const Eigen::Vector2d along = start_velocity.squaredNorm() > 0.0
                                    ? Eigen::Vector2d(step.dot(start_velocity) /
                                                      start_velocity.squaredNorm() * start_velocity)
                                    : Eigen::Vector2d(step);
  const Eigen::Vector2d across = step - along;
  struct Target
  {
    Eigen::Vector2d acceleration;
    double share;
  };
  std::vector<Target> targets;
  for (const MatchedShares& shares : kMatchedShares)
  {
    const Eigen::Vector2d remaining = (1.0 - shares.along) * along + (1.0 - shares.across) * across;
    targets.push_back({start_acceleration - remaining, 1.0 - remaining.norm() / step.norm()});
  }
  std::stable_sort(targets.begin(), targets.end(),
                   [](const Target& a, const Target& b) { return a.share > b.share; });
  StartAccelerationMatch best{trajectory, 0.0, 1.0};
  const std::size_t free_segments = std::min(kFreeKnotSegments, trajectory.segmentCount());
  for (double stretch : kFirstSegmentStretches)
  {
    for (std::size_t segment = 0; segment < free_segments; ++segment)
      for (double fraction : kFreeKnotFractions)
      {
        const FreeKnotAxis x = freeKnotAxis(trajectory.x(), segment, fraction, stretch);
        const FreeKnotAxis y = freeKnotAxis(trajectory.y(), segment, fraction, stretch);
        if (!x.controlsStart() || !y.controlsStart())
          continue;
        for (const Target& target : targets)
        {
          if (target.share <= best.matched_share)
            break;
          SplineTrajectory candidate(x.at(x.valueFor(target.acceleration.x())),
                                     y.at(y.valueFor(target.acceleration.y())),
                                     trajectory.finalHeading());
          // The change decays by ~0.27 per knot: the leading segments reject most candidates
          // cheaply; a candidate they pass is checked whole.
          if (leadingStretch(candidate, kLeadingSegments, limits) > 1.0 ||
              trajectoryStretch(candidate, limits) > 1.0 || (acceptable && !acceptable(candidate)))
            continue;
          best = {std::move(candidate), target.share, stretch};
          break;
        }
        if (best.matched_share == 1.0)
          return best;
      }
  }
  return best;
}

}  // namespace diff_drive_nav
