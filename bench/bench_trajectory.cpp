// The trajectory generator's figures (measures, asserts nothing):
//  1. solve time of the clamped spline (fixed knot times) and of the whole time allocation for
//     10, 100, 1000, 10^4 and 10^5 waypoints, per waypoint and as a ratio to the 10-waypoint run
//     (a ratio near 1 means linear in n), wall clock and CPU time of the process;
//  2. on PRM plans of the default map: the trajectory's total time against the lower bound
//     path_length / max_linear_speed, with the corner check on the planner's inflated map, and
//     against the baseline allocation (times proportional to the segment lengths, all scaled by
//     one factor until every limit holds);
//  3. synthetic PRM-like paths, 4. straight plans against L / v_max + v_max / a_max (both with
//     knots every kDefaultKnotSpacing along long edges, as the trajectory generator places them);
//  5. plans from rest next to an obstacle (a short first edge, a sharp turn, the corner check's
//     splits near it) against the same plan without the splits and the baseline allocation.
// Usage: bench_trajectory [map.yaml] [--csv DIR] [--quick]   (default: the package's
// maps/default.yaml; --csv: also trajectory_solve.csv and trajectory_totals.csv in DIR, see
// bench_csv.h, and trajectory_jamb.csv; --quick: solve times up to 10^4 waypoints)
#include <malloc.h>
#include <algorithm>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "bench_csv.h"
#include "diff_drive_nav/core/corner_check.h"
#include "diff_drive_nav/core/cpu_time.h"
#include "diff_drive_nav/core/time_allocation.h"
#include "diff_drive_nav/io/map_loader.h"
#include "diff_drive_nav/planning/prm_planner.h"

using namespace diff_drive_nav;

namespace
{
/// Timing: batches of at least kMinBatchTime [s], at least kMinBatches of them and
/// kMinMeasureTime [s] in total.
constexpr double kMinBatchTime = 0.02;
constexpr int kMinBatches = 5;
constexpr double kMinMeasureTime = 0.3;

/// A PRM-like path: straight edges of 0.3..2 m, turns of up to 120 degrees, fixed seed.
std::vector<Eigen::Vector2d> prmLikePath(std::size_t count, unsigned seed)
{
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> length(0.3, 2.0),
      turn(-2.0 * M_PI / 3.0, 2.0 * M_PI / 3.0);
  std::vector<Eigen::Vector2d> path = {{0.0, 0.0}};
  double heading = 0.0;
  while (path.size() < count)
  {
    heading += turn(random);
    path.push_back(path.back() +
                   length(random) * Eigen::Vector2d(std::cos(heading), std::sin(heading)));
  }
  return path;
}

double polylineLength(const std::vector<Eigen::Vector2d>& path)
{
  double length = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i)
    length += (path[i] - path[i - 1]).norm();
  return length;
}

/// The time of one call [s], wall clock and CPU time, each the best batch mean over at least
/// kMinBatches batches and kMinMeasureTime in total. The best batch is the least disturbed by
/// other processes on a shared machine.
struct CallTime
{
  double wall = std::numeric_limits<double>::infinity();
  double cpu = std::numeric_limits<double>::infinity();
};

template <typename Function>
CallTime timePerCall(Function&& function)
{
  using Clock = std::chrono::steady_clock;
  CallTime best;
  double total = 0.0;
  for (int batch = 0; batch < kMinBatches || total < kMinMeasureTime; ++batch)
  {
    std::size_t calls = 0;
    const Clock::time_point start = Clock::now();
    const double cpu_start = processCpuSeconds();
    double elapsed = 0.0;
    do
    {
      function();
      ++calls;
      elapsed = std::chrono::duration<double>(Clock::now() - start).count();
    } while (elapsed < kMinBatchTime);
    const double per_call = 1.0 / static_cast<double>(calls);
    best.wall = std::min(best.wall, elapsed * per_call);
    best.cpu = std::min(best.cpu, (processCpuSeconds() - cpu_start) * per_call);
    total += elapsed;
  }
  return best;
}

/// Baseline allocation: knot times proportional to the segment lengths, scaled uniformly just
/// enough to meet every limit (exact for a rest-to-rest spline, see time_allocation.h).
double uniformlyScaledDuration(const std::vector<Eigen::Vector2d>& path,
                               const TrajectoryLimits& limits)
{
  std::vector<double> knots = {0.0};
  for (std::size_t i = 1; i < path.size(); ++i)
    knots.push_back(knots.back() + (path[i] - path[i - 1]).norm() / limits.max_linear_speed);
  const SplineTrajectory unscaled = fitRestToRestTrajectory(knots, path, 0.0);
  return unscaled.duration() * std::max(1.0, requiredStretch(trajectoryPeaks(unscaled), limits));
}

/// quick: up to 10^4 waypoints (scripts/bench --quick runs in about two minutes as a whole).
void benchSolveTimes(std::ostream& csv, bool quick)
{
  const TrajectoryLimits limits;
  std::printf("1. Solve time (clamped spline, fixed knot times; and full time allocation)\n");
  std::printf("%10s %14s %12s %10s %16s %12s %10s %14s\n", "waypoints", "spline [us]",
              "ns/waypoint", "ratio", "allocation [ms]", "ns/waypoint", "ratio", "alloc CPU [ms]");
  double spline_baseline = 0.0, allocation_baseline = 0.0;
  for (std::size_t count : {10u, 100u, 1000u, 10000u, 100000u})
  {
    if (quick && count > 10000u)
      break;
    const std::vector<Eigen::Vector2d> path = prmLikePath(count, 3);
    std::vector<double> knots = {0.0};
    for (std::size_t i = 1; i < path.size(); ++i)
      knots.push_back(knots.back() + (path[i] - path[i - 1]).norm() / limits.max_linear_speed);
    const CallTime spline = timePerCall([&] { fitRestToRestTrajectory(knots, path, 0.0); });
    const CallTime allocation = timePerCall([&] { fitTimedTrajectory(path, 0.0, limits); });
    const double spline_per = spline.wall / static_cast<double>(count);
    const double allocation_per = allocation.wall / static_cast<double>(count);
    if (spline_baseline == 0.0)
    {
      spline_baseline = spline_per;
      allocation_baseline = allocation_per;
    }
    std::printf("%10zu %14.1f %12.1f %10.2f %16.2f %12.0f %10.2f %14.2f\n", count,
                spline.wall * 1e6, spline_per * 1e9, spline_per / spline_baseline,
                allocation.wall * 1e3, allocation_per * 1e9, allocation_per / allocation_baseline,
                allocation.cpu * 1e3);
    csv << count << ',' << spline.wall << ',' << allocation.wall << ',' << spline.cpu << ','
        << allocation.cpu << '\n';
  }
}

/// One row of trajectory_totals.csv: the duration against its bound and the baseline.
void writeTotal(std::ostream& csv, const char* source, double length, double bound, double duration,
                double uniform)
{
  csv << source << ',' << length << ',' << bound << ',' << duration << ',' << uniform << '\n';
}

void benchSyntheticPaths(std::ostream& csv)
{
  const TrajectoryLimits limits;
  std::printf("\n3. Synthetic PRM-like paths of 25 points (turns up to 120 degrees)\n");
  std::printf("%5s %10s %8s %8s %12s %10s\n", "seed", "length[m]", "T [s]", "T/bound",
              "uniform [s]", "T/uniform");
  double ratio_sum = 0.0, uniform_ratio_sum = 0.0;
  const unsigned seeds = 8;
  for (unsigned seed = 1; seed <= seeds; ++seed)
  {
    const std::vector<Eigen::Vector2d> path = prmLikePath(25, seed);
    const double duration =
        fitTimedTrajectory(densifyWaypoints(path, kDefaultKnotSpacing), 0.0, limits).duration();
    const double bound = polylineLength(path) / limits.max_linear_speed;
    const double uniform = uniformlyScaledDuration(path, limits);
    ratio_sum += duration / bound;
    uniform_ratio_sum += duration / uniform;
    writeTotal(csv, "synthetic", polylineLength(path), bound, duration, uniform);
    std::printf("%5u %10.2f %8.2f %8.2f %12.2f %10.2f\n", seed, polylineLength(path), duration,
                duration / bound, uniform, duration / uniform);
  }
  std::printf("mean over %u paths: T / (L / v_max) = %.2f, T / uniform = %.2f\n", seeds,
              ratio_sum / seeds, uniform_ratio_sum / seeds);
}

/// Straight plans: the duration against accelerating at a_max to v_max, cruising, braking.
void benchStraightPlans(std::ostream& csv)
{
  const TrajectoryLimits limits;
  std::printf("\n4. Straight plans (knots every %.2f m)\n", kDefaultKnotSpacing);
  std::printf("%10s %8s %22s %10s\n", "length[m]", "T [s]", "L/v_max + v_max/a_max", "ratio");
  for (double length : {1.0, 2.0, 4.0, 7.0, 10.0, 20.0})
  {
    const std::vector<Eigen::Vector2d> plan =
        densifyWaypoints({{0.0, 0.0}, {length, 0.0}}, kDefaultKnotSpacing);
    const double duration = fitTimedTrajectory(plan, 0.0, limits).duration();
    const double bound =
        length / limits.max_linear_speed + limits.max_linear_speed / limits.max_acceleration;
    writeTotal(csv, "straight", length, bound, duration,
               uniformlyScaledDuration({{0.0, 0.0}, {length, 0.0}}, limits));
    std::printf("%10.2f %8.2f %22.2f %10.3f\n", length, duration, bound, duration / bound);
  }
}

/// A plan from rest next to an obstacle: a first edge of first_edge [m] out of the inflation, a
/// turn [rad], then 1.8 m; with splits > 0 the second edge also holds the points the corner
/// check's splits leave on it (each halves the edge towards the corner).
std::vector<Eigen::Vector2d> jambPlan(double first_edge, double turn, int splits)
{
  const Eigen::Vector2d corner(first_edge, 0.0), along(std::cos(turn), std::sin(turn));
  std::vector<Eigen::Vector2d> plan = {{0.0, 0.0}, corner};
  for (int k = splits; k >= 1; --k)
    plan.push_back(corner + 1.8 / std::pow(2.0, k) * along);
  plan.push_back(corner + 1.8 * along);
  return plan;
}

/// 5. Plans from rest that start next to an obstacle (a braking to rest in a door, next to its
/// jamb): the total time with the corner check's splits against the same plan without them, and
/// against the baseline allocation of the same waypoints.
void benchJambPlans(std::ostream& csv)
{
  const TrajectoryLimits limits;
  std::printf(
      "\n5. Plans from rest next to an obstacle: a short first edge, a turn, 1.8 m "
      "(knots every %.2f m)\n",
      kDefaultKnotSpacing);
  std::printf("%9s %9s %7s %8s %10s %12s %12s %10s %11s\n", "first[m]", "turn[deg]", "splits",
              "T [s]", "T/unsplit", "T/(L/v_max)", "uniform [s]", "T/uniform", "peak[m/s]");
  for (double first_edge : {0.001, 0.01, 0.05})
    for (double turn_degrees : {45.0, 90.0, 135.0, 170.0})
    {
      const double turn = turn_degrees * M_PI / 180.0;
      double unsplit = 0.0;
      for (int splits : {0, 3, 6})
      {
        const std::vector<Eigen::Vector2d> plan = jambPlan(first_edge, turn, splits);
        const SplineTrajectory trajectory =
            fitTimedTrajectory(densifyWaypoints(plan, kDefaultKnotSpacing), 0.0, limits);
        const double duration = trajectory.duration();
        if (splits == 0)
          unsplit = duration;
        const double bound = polylineLength(plan) / limits.max_linear_speed;
        const double uniform = uniformlyScaledDuration(plan, limits);
        const double peak = trajectoryPeaks(trajectory).linear_speed;
        csv << first_edge << ',' << turn_degrees << ',' << splits << ',' << bound << ',' << duration
            << ',' << unsplit << ',' << uniform << ',' << peak << '\n';
        std::printf("%9.3f %9.0f %7d %8.2f %10.2f %12.2f %12.2f %10.2f %11.3f\n", first_edge,
                    turn_degrees, splits, duration, duration / unsplit, duration / bound, uniform,
                    duration / uniform, peak);
      }
    }
}

void benchPlannerPaths(const std::string& map_file, std::ostream& csv)
{
  const OccupancyGrid map = loadAnyMap(map_file);
  InflationParams inflation;
  PrmParams prm;
  PrmPlanner planner(map, inflation, prm);
  const OccupancyGrid& inflated = planner.inflatedMap();
  const TrajectoryLimits limits;
  const CornerCheckParams corner_check;

  // Goals: free cells of the inflated map drawn with a fixed seed, from the default start.
  std::mt19937 random(7);
  std::uniform_int_distribution<int> col(0, inflated.width() - 1), row(0, inflated.height() - 1);
  const Pose2D start{1.0, 1.0, 0.0};
  std::printf("\n2. PRM plans on %s (robot_radius %.2f m, v_max %.2f m/s, a_max %.2f m/s^2)\n",
              map_file.c_str(), inflation.robot_radius, limits.max_linear_speed,
              limits.max_acceleration);
  std::printf("%5s %7s %10s %11s %8s %8s %12s %10s %9s %10s\n", "goal", "points", "length[m]",
              "L/v_max[s]", "T [s]", "T/bound", "uniform [s]", "T/uniform", "inserted",
              "deviating");
  double ratio_sum = 0.0, uniform_ratio_sum = 0.0;
  int plans = 0;
  for (int attempt = 0; attempt < 200 && plans < 10; ++attempt)
  {
    const CellIndex cell{col(random), row(random)};
    if (!inflated.contains(cell) || inflated.at(cell) != kFreeCell)
      continue;
    Pose2D goal;
    inflated.cellCenter(cell, goal.x, goal.y);
    const PlanResult plan = planner.plan(start, goal);
    if (!plan.success || plan.waypoints.size() < 2)
      continue;
    std::vector<Eigen::Vector2d> waypoints;
    for (const Pose2D& pose : plan.waypoints)
      waypoints.emplace_back(pose.x, pose.y);
    // As the trajectory generator does: knots every kDefaultKnotSpacing along long edges.
    const CollisionFreeFit fit =
        fitCollisionFreeTrajectory(densifyWaypoints(waypoints, kDefaultKnotSpacing), goal.theta,
                                   limits, inflated, corner_check);
    const double bound = polylineLength(waypoints) / limits.max_linear_speed;
    const double ratio = fit.trajectory.duration() / bound;
    const double uniform = uniformlyScaledDuration(waypoints, limits);
    ratio_sum += ratio;
    uniform_ratio_sum += fit.trajectory.duration() / uniform;
    ++plans;
    writeTotal(csv, "prm", polylineLength(waypoints), bound, fit.trajectory.duration(), uniform);
    std::printf("%5d %7zu %10.2f %11.2f %8.2f %8.2f %12.2f %10.2f %9zu %10zu\n", plans,
                waypoints.size(), polylineLength(waypoints), bound, fit.trajectory.duration(),
                ratio, uniform, fit.trajectory.duration() / uniform, fit.inserted_waypoints,
                fit.remaining.size());
  }
  if (plans > 0)
    std::printf("mean over %d plans: T / (L / v_max) = %.2f, T / uniform = %.2f\n", plans,
                ratio_sum / plans, uniform_ratio_sum / plans);
}
}  // namespace

int main(int argc, char** argv)
{
  // Keep freed memory in the process: otherwise glibc hands the large arrays of every fit back to
  // the kernel and the next fit pays a page fault per 4 KiB, which on this kind of machine costs
  // more than the solve itself and would hide how the algorithm scales.
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  const CsvOutput csv(argc, argv);
  std::ofstream solve_csv = csv.open(
      "trajectory_solve", "waypoints,spline_time,allocation_time,spline_cpu,allocation_cpu");
  std::ofstream totals_csv = csv.open("trajectory_totals", "source,length,bound,duration,uniform");
  benchSolveTimes(solve_csv, takeFlag(argc, argv, "--quick"));
  const std::string map_file =
      argc > 1 ? argv[1] : std::string(PACKAGE_SOURCE_DIR) + "/maps/default.yaml";
  try
  {
    benchPlannerPaths(map_file, totals_csv);
  }
  catch (const std::exception& error)
  {
    std::fprintf(stderr, "bench_trajectory: planner paths skipped: %s\n", error.what());
  }
  benchSyntheticPaths(totals_csv);
  benchStraightPlans(totals_csv);
  std::ofstream jamb_csv =
      csv.open("trajectory_jamb",
               "first_edge,turn_degrees,splits,bound,duration,unsplit,uniform,peak_speed");
  benchJambPlans(jamb_csv);
  return 0;
}
