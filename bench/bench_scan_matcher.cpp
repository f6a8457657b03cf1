// bench_scan_matcher: the scan matcher's time and accuracy per scan at the simulator's 360
// beams, on the package's default map (ROS-free; measures, asserts nothing).
//   bench_scan_matcher [--csv DIR]
// Scans are ray cast by the simulator's LaserScanner (5 mm noise) at random free poses of
// maps/default.yaml. Every scan (the localizer's small correlative window, then Gauss-Newton;
// and Gauss-Newton alone for comparison): seeded 2 cm / 1 deg off, as odometry is between two
// scans. Full window (the start, /initialpose, lost): seeded 0.3 m / 15 deg off. Times are
// wall-clock per scan; the baselines are the scan period of the 10 Hz laser (the share of one
// core the matcher takes) and Gauss-Newton alone in the same run.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "bench_csv.h"
#include "diff_drive_nav/core/angles.h"
#include "diff_drive_nav/core/distance_field.h"
#include "diff_drive_nav/core/inflation.h"
#include "diff_drive_nav/core/kinematics.h"
#include "diff_drive_nav/core/laser_scanner.h"
#include "diff_drive_nav/core/localizer.h"
#include "diff_drive_nav/core/scan_matcher.h"
#include "diff_drive_nav/io/map_loader.h"

using namespace diff_drive_nav;

namespace
{
constexpr int kPoses = 200;
constexpr double kScanPeriod = 0.1;  // [s], the simulated laser's 10 Hz
const Pose2D kMount{0.1, 0.0, 0.0};
/// The localizer's small window of every scan (LocalizerParams::tracking_*_window) [m, rad].
const Pose2D kTrackingWindow{LocalizerParams().tracking_linear_window, 0.0,
                             LocalizerParams().tracking_angular_window};

double percentile(std::vector<double> values, double fraction)
{
  std::sort(values.begin(), values.end());
  return values[static_cast<std::size_t>(std::lround(fraction * (values.size() - 1)))];
}

struct Stats
{
  std::vector<double> seconds, position, heading;
  int recovered = 0;  // within 1 cm and 0.3 deg of the truth
};
}  // namespace

int main(int argc, char** argv)
{
  CsvOutput csv(argc, argv);
  const OccupancyGrid map = loadMapYaml(std::string(PACKAGE_SOURCE_DIR) + "/maps/default.yaml");
  ScanMatcher matcher{ScanMatcherParams()};
  const auto build_begin = std::chrono::steady_clock::now();
  const DistanceField field(map, 65, 0.5);
  matcher.setField(field);
  const double build_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - build_begin).count();
  LaserScanParams laser;
  LaserScanner scanner(laser, 7);
  std::mt19937 random(11);
  std::uniform_real_distribution<double> ux(0.3, 9.7), uy(0.3, 7.7), ut(-M_PI, M_PI), sign(-1, 1);
  Stats refine, tracking, search;
  for (int n = 0; n < kPoses;)
  {
    const Pose2D truth{ux(random), uy(random), ut(random)};
    // Free poses only: the robot disc clear of the walls.
    if (field.value(truth.x, truth.y) < 0.25)
      continue;
    ++n;
    RangeScan scan;
    scan.angle_min = laser.angleMin();
    scan.angle_increment = laser.angleIncrement();
    scan.range_min = laser.range_min;
    scan.range_max = laser.range_max;
    scan.ranges = scanner.scan(composePoses(truth, kMount), &map, 65, ObstacleSet());
    const ScanPoints points = toScanPoints(scan, kMount);
    auto run = [&](Stats& stats, const Pose2D& offset, double linear, double angular)
    {
      const double a = sign(random) > 0 ? 1.0 : -1.0, b = sign(random) > 0 ? 1.0 : -1.0;
      const Pose2D seed{truth.x + a * offset.x, truth.y + b * offset.y,
                        truth.theta + (a * b) * offset.theta};
      const auto begin = std::chrono::steady_clock::now();
      const MatchResult result = linear > 0.0 ? matcher.search(points, seed, linear, angular)
                                              : matcher.refine(points, seed);
      stats.seconds.push_back(
          std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count());
      const double position = std::hypot(result.pose.x - truth.x, result.pose.y - truth.y);
      const double heading = std::abs(angleDifference(result.pose.theta, truth.theta));
      stats.position.push_back(position);
      stats.heading.push_back(heading);
      stats.recovered += position < 0.01 && heading < 0.3 * M_PI / 180.0 ? 1 : 0;
    };
    const Pose2D near{0.02 / std::sqrt(2.0), 0.02 / std::sqrt(2.0), M_PI / 180.0};
    run(refine, near, 0.0, 0.0);
    run(tracking, near, kTrackingWindow.x, kTrackingWindow.theta);
    run(search, Pose2D{0.3 / std::sqrt(2.0), 0.3 / std::sqrt(2.0), 15.0 * M_PI / 180.0},
        matcher.params().search_linear_window, matcher.params().search_angular_window);
  }

  std::printf(
      "Scan matcher on maps/default.yaml (200 x 160 cells), %d beams, %d random free "
      "poses; distance field + score grid built in %.2f ms\n\n",
      laser.num_beams, kPoses, 1000.0 * build_seconds);
  std::printf(
      "| match | seed error | recovered (< 1 cm, 0.3 deg) | median time | p95 time | "
      "median / scan period | position error median / max | heading error max |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  std::ofstream table = csv.open("scan_matcher",
                                 "match,seed_error,recovered,poses,time_median,time_p95,"
                                 "position_median,position_max,heading_max");
  auto row = [&](const char* name, const char* seed, const Stats& s)
  {
    const double median = percentile(s.seconds, 0.5), p95 = percentile(s.seconds, 0.95);
    std::printf("| %s | %s | %d / %d | %.3f ms | %.3f ms | %.2f %% | %.2f / %.2f mm | %.3f deg |\n",
                name, seed, s.recovered, kPoses, 1000.0 * median, 1000.0 * p95,
                100.0 * median / kScanPeriod, 1000.0 * percentile(s.position, 0.5),
                1000.0 * percentile(s.position, 1.0), percentile(s.heading, 1.0) * 180.0 / M_PI);
    table << name << "," << seed << "," << s.recovered << "," << kPoses << "," << median << ","
          << p95 << "," << percentile(s.position, 0.5) << "," << percentile(s.position, 1.0) << ","
          << percentile(s.heading, 1.0) << "\n";
  };
  row("Gauss-Newton alone", "2 cm / 1 deg", refine);
  row("every scan: small window + Gauss-Newton", "2 cm / 1 deg", tracking);
  row("full window + Gauss-Newton (start; lost)", "30 cm / 15 deg", search);
  std::printf("\nmedian times over Gauss-Newton alone: every scan %.1f x, full window %.0f x\n",
              percentile(tracking.seconds, 0.5) / percentile(refine.seconds, 0.5),
              percentile(search.seconds, 0.5) / percentile(refine.seconds, 0.5));
  return 0;
}
