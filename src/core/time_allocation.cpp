#include "diff_drive_nav/core/time_allocation.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "diff_drive_nav/core/robot_params.h"

namespace diff_drive_nav
{
namespace
{
/// Bisection steps for a root of v . a: halves the bracket below 1e-18 of the segment.
constexpr int kBisectionSteps = 60;
/// A change of one segment's duration reaches the knot slopes k knots away attenuated by about
/// (2 - sqrt(3))^k ~ 0.27^k (the decay of the tridiagonal system's inverse), below 1e-6 at
/// k = 12: farther segments keep their measured peaks while stretching. The final check over
/// every segment does not rely on this.
constexpr std::size_t kInfluenceRadius = 12;
/// Golden-section steps refining a yaw-rate peak: shrink the bracket by 0.618^30 ~ 5e-7.
constexpr int kGoldenSectionSteps = 30;

/// A cubic c3 s^3 + c2 s^2 + c1 s + c0.
struct Cubic
{
  double c3 = 0.0, c2 = 0.0, c1 = 0.0, c0 = 0.0;
  double operator()(double s) const { return ((c3 * s + c2) * s + c1) * s + c0; }
};

/// v . a of a segment, the derivative of |v|^2 / 2: per axis
/// (3 a s^2 + 2 b s + c)(6 a s + 2 b) = 18 a^2 s^3 + 18 a b s^2 + (4 b^2 + 6 a c) s + 2 b c.
Cubic speedSquaredSlope(const CubicSegment& x, const CubicSegment& y)
{
  Cubic g;
  g.c3 = 18.0 * (x.a * x.a + y.a * y.a);
  g.c2 = 18.0 * (x.a * x.b + y.a * y.b);
  g.c1 = 4.0 * (x.b * x.b + y.b * y.b) + 6.0 * (x.a * x.c + y.a * y.c);
  g.c0 = 2.0 * (x.b * x.c + y.b * y.c);
  return g;
}

/// Real roots of q2 s^2 + q1 s + q0 (the numerically stable form, also for tiny q2).
std::vector<double> quadraticRoots(double q2, double q1, double q0)
{
  if (q2 == 0.0)
    return q1 != 0.0 ? std::vector<double>{-q0 / q1} : std::vector<double>{};
  const double discriminant = q1 * q1 - 4.0 * q2 * q0;
  if (discriminant < 0.0)
    return {};
  const double q = -0.5 * (q1 + std::copysign(std::sqrt(discriminant), q1));
  std::vector<double> roots = {q / q2};
  if (q != 0.0)
    roots.push_back(q0 / q);
  return roots;
}

/// The root of g in [low, high], where g changes sign, by bisection.
double bisectRoot(const Cubic& g, double low, double high)
{
  const bool rising = g(low) < 0.0;
  for (int step = 0; step < kBisectionSteps; ++step)
  {
    const double middle = 0.5 * (low + high);
    if ((g(middle) < 0.0) == rising)
      low = middle;
    else
      high = middle;
  }
  return 0.5 * (low + high);
}

/// Exact peak speed of a segment: the roots of g' cut [0, h] into pieces where g = v . a is
/// monotonic, so each piece holds at most one sign change of g, i.e. one extremum of |v|.
double peakSpeed(const CubicSegment& x, const CubicSegment& y, double duration)
{
  auto speed = [&](double s) { return std::hypot(x.firstDerivative(s), y.firstDerivative(s)); };
  const Cubic g = speedSquaredSlope(x, y);
  std::vector<double> cuts = {0.0, duration};
  for (double root : quadraticRoots(3.0 * g.c3, 2.0 * g.c2, g.c1))
    if (root > 0.0 && root < duration)
      cuts.push_back(root);
  std::sort(cuts.begin(), cuts.end());
  double peak = std::max(speed(0.0), speed(duration));
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k)
    if ((g(cuts[k]) < 0.0) != (g(cuts[k + 1]) < 0.0))
      peak = std::max(peak, speed(bisectRoot(g, cuts[k], cuts[k + 1])));
  return peak;
}

/// Largest |omega_r| on [low, high] around a sampled local maximum, by golden-section search
/// (|omega_r| is unimodal there unless the samples missed a feature narrower than their step).
double refineYawRatePeak(const SplineTrajectory& trajectory, std::size_t i, double low, double high)
{
  auto yaw_rate = [&](double s)
  { return std::abs(trajectory.evaluateInSegment(i, s).angular_speed); };
  const double ratio = 0.5 * (std::sqrt(5.0) - 1.0);
  double left = high - ratio * (high - low), right = low + ratio * (high - low);
  double left_value = yaw_rate(left), right_value = yaw_rate(right);
  for (int step = 0; step < kGoldenSectionSteps; ++step)
  {
    if (left_value > right_value)
    {
      high = right;
      right = left, right_value = left_value;
      left = high - ratio * (high - low), left_value = yaw_rate(left);
    }
    else
    {
      low = left;
      left = right, left_value = right_value;
      right = low + ratio * (high - low), right_value = yaw_rate(right);
    }
  }
  return std::max(left_value, right_value);
}

/// Peak |omega_r| of a segment: kYawRateSamples samples, each local maximum among them refined.
double peakYawRate(const SplineTrajectory& trajectory, std::size_t i, double duration)
{
  const double step = duration / static_cast<double>(kYawRateSamples - 1);
  std::array<double, kYawRateSamples> samples;
  for (std::size_t k = 0; k < kYawRateSamples; ++k)
    samples[k] =
        std::abs(trajectory.evaluateInSegment(i, step * static_cast<double>(k)).angular_speed);
  double peak = *std::max_element(samples.begin(), samples.end());
  for (std::size_t k = 0; k < kYawRateSamples; ++k)
  {
    const bool above_previous = k == 0 || samples[k] >= samples[k - 1];
    const bool above_next = k + 1 == kYawRateSamples || samples[k] >= samples[k + 1];
    if (above_previous && above_next)
    {
      const double low = step * static_cast<double>(k == 0 ? 0 : k - 1);
      const double high = std::min(duration, step * static_cast<double>(k + 1));
      peak = std::max(peak, refineYawRatePeak(trajectory, i, low, high));
    }
  }
  return peak;
}

/// Marks the segments whose peaks a change of segment i's duration can move noticeably.
void markNeighbourhood(std::size_t i, std::vector<bool>& changed)
{
  const std::size_t first = i > kInfluenceRadius ? i - kInfluenceRadius : 0;
  const std::size_t last = std::min(changed.size() - 1, i + kInfluenceRadius);
  std::fill(changed.begin() + static_cast<std::ptrdiff_t>(first),
            changed.begin() + static_cast<std::ptrdiff_t>(last) + 1, true);
}

SplineTrajectory fitWithDurations(const std::vector<Eigen::Vector2d>& waypoints,
                                  const std::vector<double>& durations, double final_heading)
{
  std::vector<double> knot_times(durations.size() + 1, 0.0);
  for (std::size_t i = 0; i < durations.size(); ++i)
    knot_times[i + 1] = knot_times[i] + durations[i];
  return fitRestToRestTrajectory(knot_times, waypoints, final_heading);
}

/// Step 3 of the method: stretches the segments that break a limit, from the lower bounds.
SplineTrajectory stretchedLocally(const std::vector<Eigen::Vector2d>& waypoints,
                                  std::vector<double> durations, double final_heading,
                                  const TrajectoryLimits& limits)
{
  SplineTrajectory trajectory = fitWithDurations(waypoints, durations, final_heading);
  std::vector<MotionPeaks> peaks(durations.size());
  std::vector<bool> changed(durations.size(), true);  // peaks to (re)measure
  for (std::size_t round = 0; round < kMaxStretchRounds; ++round)
  {
    std::vector<std::size_t> stretched;
    for (std::size_t i = 0; i < durations.size(); ++i)
    {
      if (changed[i])
        peaks[i] = segmentPeaks(trajectory, i);
      const double stretch = requiredStretch(peaks[i], limits);
      if (stretch > 1.0 + kStretchTolerance)
      {
        durations[i] *= std::sqrt(stretch);  // damped step, see the header
        stretched.push_back(i);
      }
    }
    if (stretched.empty())
      break;
    std::fill(changed.begin(), changed.end(), false);
    for (std::size_t i : stretched)
      markNeighbourhood(i, changed);
    trajectory = fitWithDurations(waypoints, durations, final_heading);
  }
  return trajectory;
}

/// Step 4 of the method: the same rest-to-rest spline slowed down uniformly until every limit
/// holds (unchanged when they already do).
SplineTrajectory scaledToLimits(const SplineTrajectory& trajectory,
                                const std::vector<Eigen::Vector2d>& waypoints,
                                const TrajectoryLimits& limits)
{
  const double stretch = requiredStretch(trajectoryPeaks(trajectory), limits);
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
  const double duration = trajectory.knotTimes()[i + 1] - trajectory.knotTimes()[i];
  MotionPeaks peaks;
  peaks.linear_speed = peakSpeed(x, y, duration);
  peaks.acceleration =
      std::max(std::hypot(x.secondDerivative(0.0), y.secondDerivative(0.0)),
               std::hypot(x.secondDerivative(duration), y.secondDerivative(duration)));
  peaks.angular_speed = peakYawRate(trajectory, i, duration);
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

SplineTrajectory fitTimedTrajectory(const std::vector<Eigen::Vector2d>& waypoints,
                                    double final_heading, const TrajectoryLimits& limits)
{
  requireUsableWaypoints(waypoints);
  limits.validate();
  std::vector<double> lower_bounds(waypoints.size() - 1);
  for (std::size_t i = 0; i < lower_bounds.size(); ++i)
    lower_bounds[i] = (waypoints[i + 1] - waypoints[i]).norm() / limits.max_linear_speed;

  const SplineTrajectory stretched = scaledToLimits(
      stretchedLocally(waypoints, lower_bounds, final_heading, limits), waypoints, limits);
  const SplineTrajectory uniform =
      scaledToLimits(fitWithDurations(waypoints, lower_bounds, final_heading), waypoints, limits);
  return stretched.duration() <= uniform.duration() ? stretched : uniform;
}

}  // namespace diff_drive_nav
