#include "diff_drive_nav/core/time_allocation.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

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
/// Segments on either side of an offending one that are slowed down with it.
constexpr std::size_t kStretchRadius = 1;
/// Iterations of the safeguarded Newton search for one root (bisection halves the bracket at
/// least every other step, so this is more than double precision needs).
constexpr int kMaxRootIterations = 100;
/// A root's bracket is refined down to this fraction of the segment's duration: the peak of a
/// smooth function found that close to its extremum is exact to ~1e-18 of its curvature.
constexpr double kRootTolerance = 1e-9;
/// Bisection steps of cubicTime(): 2^-20 of the bracket.
constexpr int kCubicTimeSteps = 20;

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
double peakYawRate(const SplineTrajectory& trajectory, std::size_t i, const Polynomial& d,
                   double duration)
{
  const CubicSegment& x = trajectory.x().segments()[i];
  const CubicSegment& y = trajectory.y().segments()[i];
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
    return std::abs(trajectory.evaluateInSegment(i, s).angular_speed);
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
/// Distance from the origin to the triangle (p0, p1, p2) [m/s]; 0 when it holds the origin.
double distanceToTriangle(const Eigen::Vector2d& p0, const Eigen::Vector2d& p1,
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
    return (a + along * edge).norm();
  };
  return std::min({to_edge(p0, p1), to_edge(p1, p2), to_edge(p2, p0)});
}

/// The peaks of segment i, except that a speed or yaw-rate peak is only bounded when the bound
/// is within its limit (the exact search is then not needed to know that the limit holds, and
/// requiredStretch() is the same whenever any limit is broken). Bounds: the velocity is a
/// quadratic Bezier curve in local time, inside the triangle of its control points v(0),
/// v(0) + v'(0) h / 2, v(h), so |v| is at most their largest norm and at least the triangle's
/// distance from the origin; |omega_r| = |cross(v, a)| / |v|^2 <= max |a| / min |v|.
MotionPeaks peaksWithin(const SplineTrajectory& trajectory, std::size_t i,
                        const TrajectoryLimits& limits)
{
  const CubicSegment& x = trajectory.x().segments()[i];
  const CubicSegment& y = trajectory.y().segments()[i];
  const double h = trajectory.knotTimes()[i + 1] - trajectory.knotTimes()[i];
  MotionPeaks peaks;
  peaks.acceleration = std::max(std::hypot(x.secondDerivative(0.0), y.secondDerivative(0.0)),
                                std::hypot(x.secondDerivative(h), y.secondDerivative(h)));
  const Eigen::Vector2d p0(x.c, y.c), p1(x.c + x.b * h, y.c + y.b * h),
      p2(x.firstDerivative(h), y.firstDerivative(h));
  const double speed_bound = std::max({p0.norm(), p1.norm(), p2.norm()});
  const double lowest_bound = distanceToTriangle(p0, p1, p2);
  const bool speed_within = speed_bound <= limits.max_linear_speed;
  const bool yaw_within =
      lowest_bound >= kRestSpeed && peaks.acceleration <= limits.max_angular_speed * lowest_bound;
  if (speed_within && yaw_within)
  {
    peaks.linear_speed = speed_bound;
    peaks.angular_speed = peaks.acceleration / lowest_bound;
    return peaks;
  }
  const Polynomial speed_squared = speedSquared(x, y);
  double lowest_speed = 0.0;
  speedRange(speed_squared, h, peaks.linear_speed, lowest_speed);
  if (yaw_within)
    peaks.angular_speed = peaks.acceleration / lowest_bound;
  else if (lowest_speed >= kRestSpeed &&
           peaks.acceleration <= limits.max_angular_speed * lowest_speed)
    peaks.angular_speed = peaks.acceleration / lowest_speed;
  else
    peaks.angular_speed = peakYawRate(trajectory, i, speed_squared, h);
  return peaks;
}

/// requiredStretch() from the speed and acceleration at the knots only: a lower bound of the
/// trajectory's.
double knotStretch(const SplineTrajectory& trajectory, const TrajectoryLimits& limits)
{
  double stretch = 0.0;
  const std::vector<CubicSegment>& xs = trajectory.x().segments();
  const std::vector<CubicSegment>& ys = trajectory.y().segments();
  for (std::size_t i = 0; i < xs.size(); ++i)
  {
    MotionPeaks at_knot;
    at_knot.linear_speed = std::hypot(xs[i].c, ys[i].c);
    at_knot.acceleration = 2.0 * std::hypot(xs[i].b, ys[i].b);
    stretch = std::max(stretch, requiredStretch(at_knot, limits));
  }
  return stretch;
}

/// requiredStretch() over every segment, with peaksWithin().
double trajectoryStretch(const SplineTrajectory& trajectory, const TrajectoryLimits& limits)
{
  double stretch = 0.0;
  for (std::size_t i = 0; i < trajectory.segmentCount(); ++i)
    stretch = std::max(stretch, requiredStretch(peaksWithin(trajectory, i, limits), limits));
  return stretch;
}

/// Marks the segments whose peaks a change of segment i's duration can move noticeably.
void markNeighbourhood(std::size_t i, std::vector<bool>& changed)
{
  const std::size_t first = i > kInfluenceRadius ? i - kInfluenceRadius : 0;
  const std::size_t last = std::min(changed.size() - 1, i + kInfluenceRadius);
  std::fill(changed.begin() + static_cast<std::ptrdiff_t>(first),
            changed.begin() + static_cast<std::ptrdiff_t>(last) + 1, true);
}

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

/// Step 2 of the method: stretches the segments that break a limit.
SplineTrajectory stretchedLocally(const std::vector<Eigen::Vector2d>& waypoints,
                                  std::vector<double> durations, double final_heading,
                                  const Eigen::Vector2d& start_velocity,
                                  const TrajectoryLimits& limits)
{
  SplineTrajectory trajectory =
      fitWithDurations(waypoints, durations, final_heading, start_velocity);
  std::vector<MotionPeaks> peaks(durations.size());
  std::vector<bool> changed(durations.size(), true);  // peaks to (re)measure
  std::vector<std::size_t> stretched;
  for (std::size_t round = 0; round < kMaxStretchRounds; ++round)
  {
    stretched.clear();
    for (std::size_t i = 0; i < durations.size(); ++i)
    {
      if (changed[i])
        peaks[i] = peaksWithin(trajectory, i, limits);
      if (requiredStretch(peaks[i], limits) > 1.0 + kStretchTolerance)
        stretched.push_back(i);
    }
    if (stretched.empty())
      break;
    // Each offending segment is slowed down by its ratio and its neighbours by the square root
    // of it: scaled (nearly) together, the segments around it keep the shape of the curve
    // there, as a uniform scaling would, so the ratio is about what they need, while slowing
    // the neighbours less keeps a ramp's overshoot from spreading.
    std::vector<double> factors(durations.size(), 1.0);
    for (std::size_t i : stretched)
    {
      const double stretch = requiredStretch(peaks[i], limits);
      const std::size_t first = i > kStretchRadius ? i - kStretchRadius : 0;
      const std::size_t last = std::min(durations.size() - 1, i + kStretchRadius);
      for (std::size_t j = first; j <= last; ++j)
        factors[j] = std::max(factors[j], j == i ? stretch : std::sqrt(stretch));
    }
    for (std::size_t i = 0; i < durations.size(); ++i)
      durations[i] *= factors[i];
    std::fill(changed.begin(), changed.end(), false);
    for (std::size_t i = 0; i < durations.size(); ++i)
      if (factors[i] > 1.0)
        markNeighbourhood(i, changed);
    trajectory = fitWithDurations(waypoints, durations, final_heading, start_velocity);
  }
  return trajectory;
}

/// Step 3 of the method: the same rest-to-rest spline slowed down uniformly until every limit
/// holds (unchanged when they already do).
SplineTrajectory scaledToLimits(const SplineTrajectory& trajectory,
                                const std::vector<Eigen::Vector2d>& waypoints,
                                const TrajectoryLimits& limits)
{
  const double stretch = trajectoryStretch(trajectory, limits);
  if (stretch <= 1.0)
    return trajectory;
  std::vector<double> knot_times = trajectory.knotTimes();
  for (double& time : knot_times)
    time *= stretch;
  return fitRestToRestTrajectory(knot_times, waypoints, trajectory.finalHeading());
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
  const CubicSegment& x = trajectory.x().segments()[i];
  const CubicSegment& y = trajectory.y().segments()[i];
  const double h = trajectory.knotTimes()[i + 1] - trajectory.knotTimes()[i];
  const Polynomial speed_squared = speedSquared(x, y);
  MotionPeaks peaks;
  double lowest_speed = 0.0;
  speedRange(speed_squared, h, peaks.linear_speed, lowest_speed);
  peaks.acceleration = std::max(std::hypot(x.secondDerivative(0.0), y.secondDerivative(0.0)),
                                std::hypot(x.secondDerivative(h), y.secondDerivative(h)));
  peaks.angular_speed = peakYawRate(trajectory, i, speed_squared, h);
  return peaks;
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
                                              double max_spacing, double corner_length)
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
      for (std::size_t k = begin > 0.0 ? 0 : 1; k <= pieces; ++k)
      {
        const double along =
            begin + (end - begin) * static_cast<double>(k) / static_cast<double>(pieces);
        if (along < length * (1.0 - 1e-12))
          dense.push_back(from + (along / length) * edge);
      }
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
    const SplineTrajectory moving =
        stretchedLocally(waypoints, durations, final_heading, start_velocity, strict);
    if (trajectoryStretch(moving, limits) <= 1.0)
      return moving;
    return fitTimedTrajectory(waypoints, final_heading, limits, Eigen::Vector2d::Zero());
  }
  const SplineTrajectory stretched =
      stretchedLocally(waypoints, durations, final_heading, start_velocity, limits);
  const SplineTrajectory profiled = scaledToLimits(stretched, waypoints, limits);
  std::vector<double> lower_bounds(waypoints.size() - 1);
  for (std::size_t i = 0; i < lower_bounds.size(); ++i)
    lower_bounds[i] = (waypoints[i + 1] - waypoints[i]).norm() / limits.max_linear_speed;
  const SplineTrajectory unscaled =
      fitWithDurations(waypoints, lower_bounds, final_heading, start_velocity);
  // Step 4 scales by at least the worst ratio at the knots (speed and acceleration there cost
  // O(1) each): when even that cannot beat the profiled trajectory, its peak search is skipped.
  if (unscaled.duration() * std::max(1.0, knotStretch(unscaled, limits)) >= profiled.duration())
    return profiled;
  const SplineTrajectory uniform = scaledToLimits(unscaled, waypoints, limits);
  return profiled.duration() <= uniform.duration() ? profiled : uniform;
}

}  // namespace diff_drive_nav
