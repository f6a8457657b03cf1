// Hand-overs from a moving reference (measures, asserts nothing). On PRM plans of each map
// (random free start and goal cells, fixed seed) the trajectory from rest is fitted as the
// trajectory generator fits it (knots every kDefaultKnotSpacing, the corner check on the
// planner's inflated map); every kHandoverPeriod along it the reference's state (position,
// velocity, acceleration) is handed over to a new plan from there, made by the same planner:
// to the same goal (a replan, as exploration and the obstacle detours make them) and to a new
// random goal. Each hand-over is built as the trajectory generator's onPlan() builds it (the
// plan points the hand-over point has passed dropped, densifyWaypoints without the rest
// pieces, the corner check with the start velocity), then matchStartAcceleration() matches the
// reference's acceleration within the limits and in free space (the check of
// withMatchedAcceleration()). Per hand-over: whether the acceleration was matched (wholly,
// partly, not at all) and with which lengthening of the first segment; if not wholly, why the
// first candidate (the first segment as the time allocation timed it, the free knot in its
// middle: the only one before) fails (which limit it breaks, in which segment; or that it
// leaves free space); and the acceleration step |a_reference - a_new(0)| of the trajectory used.
// The baseline in the same run: that first candidate alone, as withStartAcceleration() had it.
// Usage: bench_handover MAP.yaml... [--csv DIR]   (default: the package's maps/default.yaml;
// --csv: handover.csv, one row per hand-over)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "bench_csv.h"
#include "diff_drive_nav/core/corner_check.h"
#include "diff_drive_nav/core/time_allocation.h"
#include "diff_drive_nav/io/map_loader.h"
#include "diff_drive_nav/planning/prm_planner.h"

using namespace diff_drive_nav;

namespace
{
/// Time between two hand-overs along one trajectory [s].
constexpr double kHandoverPeriod = 0.25;
/// Plans per map (each with its hand-overs).
constexpr int kPlansPerMap = 12;
/// The trajectory generator's hand-over rules (trajectory_generator_node.cpp).
constexpr double kMinHandoverSpeed = 0.05;
constexpr double kMinHandoverSpacing = 0.05;
/// config/trajectory_generator.yaml's corner_clearance_margin [m].
constexpr double kCornerClearanceMargin = 0.02;
/// Limits far above any trajectory's peaks: withStartAcceleration() then returns the matched
/// spline whatever its peaks, to find out which limit it breaks.
constexpr double kUnlimited = 1e9;

std::vector<Eigen::Vector2d> points(const PlanResult& plan)
{
  std::vector<Eigen::Vector2d> waypoints;
  for (const Pose2D& pose : plan.waypoints)
    waypoints.emplace_back(pose.x, pose.y);
  return waypoints;
}

/// The map's name in the table: its folder (turtlebot3_world/map.yaml), or the file's stem for
/// a map among others (maps/default.yaml).
std::string mapName(const std::string& map_file)
{
  const std::size_t slash = map_file.find_last_of('/');
  const std::string file = slash == std::string::npos ? map_file : map_file.substr(slash + 1);
  const std::string stem = file.substr(0, file.find_last_of('.'));
  if (slash == std::string::npos || slash == 0)
    return stem;
  const std::size_t before = map_file.find_last_of('/', slash - 1);
  const std::string folder =
      map_file.substr(before == std::string::npos ? 0 : before + 1,
                      slash - (before == std::string::npos ? 0 : before + 1));
  return folder == "maps" ? stem : folder;
}

/// One hand-over's outcome.
struct Outcome
{
  std::string result;  ///< matched, partly_matched, unmatched, not_handed_over
  /// Not (fully) matched: the limits the first candidate breaks (speed, yaw_rate,
  /// acceleration), or free_space when it meets them but leaves free space.
  std::string broken;
  int segment = -1;              ///< The segment of the worst ratio of the matched spline
  double ratio = 0.0;            ///< Its requiredStretch()
  double step = 0.0;             ///< |a_reference - a_new(0)| of the trajectory used [m/s^2]
  double step_along = 0.0;       ///< Its component along the reference's velocity [m/s^2]
  double step_across = 0.0;      ///< Its component across it (to the left) [m/s^2]
  double first_duration = 0.0;   ///< Duration of the velocity-only trajectory's first segment [s]
  double share = 0.0;            ///< StartAccelerationMatch::matched_share
  double match_time = 0.0;       ///< Wall time of matchStartAcceleration() [s]
  bool first_candidate = false;  ///< Whether the baseline (the first candidate alone) matched
  double first_candidate_step = 0.0;  ///< The baseline's acceleration step [m/s^2]
  double first_stretch = 1.0;         ///< StartAccelerationMatch::first_stretch
};

Outcome handOver(const TrajectoryPoint& reference, const std::vector<Eigen::Vector2d>& plan,
                 double final_heading, const TrajectoryLimits& limits,
                 const OccupancyGrid& inflated, const CornerCheckParams& corner_check)
{
  Outcome outcome;
  outcome.result = "not_handed_over";
  std::size_t first = 1;
  while (first + 1 < plan.size() && (plan[first] - reference.position).norm() < kMinHandoverSpacing)
    ++first;
  const Eigen::Vector2d ahead = plan[first] - reference.position;
  if (ahead.norm() < kMinWaypointSpacing || ahead.dot(reference.velocity) <= 0.0)
    return outcome;
  std::vector<Eigen::Vector2d> from_handover = {reference.position};
  from_handover.insert(from_handover.end(), plan.begin() + static_cast<std::ptrdiff_t>(first),
                       plan.end());
  const double speed = reference.velocity.norm();
  const Eigen::Vector2d start_velocity =
      reference.velocity * std::min(1.0, limits.max_linear_speed / speed);
  const CollisionFreeFit fit = fitCollisionFreeTrajectory(
      densifyWaypoints(from_handover, kDefaultKnotSpacing, kDefaultCornerLength,
                       /*from_rest=*/false),
      final_heading, limits, inflated, corner_check, start_velocity);
  if (!fit.remaining.empty() || fit.trajectory.evaluate(0.0).linear_speed < kMinHandoverSpeed)
    return outcome;
  const SplineTrajectory& moving = fit.trajectory;
  outcome.first_duration = moving.knotTimes()[1];
  // Free space as withMatchedAcceleration() checks it.
  auto in_free_space = [&](const SplineTrajectory& candidate)
  {
    std::vector<Eigen::Vector2d> knots;
    for (std::size_t k = 0; k < candidate.knotTimes().size(); ++k)
      knots.push_back(candidate.waypoint(k));
    return findDeviations(candidate, knots, inflated, limits.max_linear_speed,
                          corner_check.clearance)
        .empty();
  };
  const auto begin = std::chrono::steady_clock::now();
  const StartAccelerationMatch match =
      matchStartAcceleration(moving, reference.acceleration, limits, in_free_space);
  outcome.match_time =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  outcome.share = match.matched_share;
  outcome.first_stretch = match.first_stretch;
  const SplineTrajectory* used = &match.trajectory;
  // The baseline, the only candidate before: the first segment as the time allocation timed
  // it, the free knot in its middle (the first candidate, which within unlimited limits is
  // taken whatever its peaks), kept when it meets the limits and stays in free space, else the
  // velocity-only trajectory.
  TrajectoryLimits unlimited;
  unlimited.max_linear_speed = unlimited.max_angular_speed = unlimited.max_acceleration =
      kUnlimited;
  const SplineTrajectory unchecked =
      matchStartAcceleration(moving, reference.acceleration, unlimited).trajectory;
  outcome.first_candidate =
      requiredStretch(trajectoryPeaks(unchecked), limits) <= 1.0 && in_free_space(unchecked);
  outcome.first_candidate_step =
      ((outcome.first_candidate ? unchecked : moving).evaluate(0.0).acceleration -
       reference.acceleration)
          .norm();
  if (match.matched_share == 1.0)
    outcome.result = "matched";
  else
  {
    outcome.result = match.matched_share > 0.0 ? "partly_matched" : "unmatched";
    // Why the first candidate fails: which limit it breaks, where.
    MotionPeaks peaks;
    for (std::size_t i = 0; i < unchecked.segmentCount(); ++i)
    {
      const MotionPeaks segment = segmentPeaks(unchecked, i);
      const double ratio = requiredStretch(segment, limits);
      if (ratio > outcome.ratio)
      {
        outcome.ratio = ratio;
        outcome.segment = static_cast<int>(i);
      }
      peaks.linear_speed = std::max(peaks.linear_speed, segment.linear_speed);
      peaks.angular_speed = std::max(peaks.angular_speed, segment.angular_speed);
      peaks.acceleration = std::max(peaks.acceleration, segment.acceleration);
    }
    if (peaks.linear_speed > limits.max_linear_speed)
      outcome.broken += "speed ";
    if (peaks.angular_speed > limits.max_angular_speed)
      outcome.broken += "yaw_rate ";
    if (peaks.acceleration > limits.max_acceleration)
      outcome.broken += "acceleration ";
    if (outcome.broken.empty())
      outcome.broken = "free_space";
  }
  const Eigen::Vector2d step = used->evaluate(0.0).acceleration - reference.acceleration;
  outcome.step = step.norm();
  const Eigen::Vector2d direction = reference.velocity.normalized();
  outcome.step_along = step.dot(direction);
  outcome.step_across = direction.x() * step.y() - direction.y() * step.x();
  return outcome;
}

void benchMap(const std::string& map_file, std::ostream& csv, std::map<std::string, int>& totals)
{
  const OccupancyGrid map = loadAnyMap(map_file);
  InflationParams inflation;
  PrmParams prm;
  PrmPlanner planner(map, inflation, prm);
  const OccupancyGrid& inflated = planner.inflatedMap();
  const TrajectoryLimits limits;
  CornerCheckParams corner_check;
  corner_check.clearance = inflation.robot_radius + kCornerClearanceMargin;
  const std::string name = mapName(map_file);
  std::mt19937 random(11);
  std::uniform_int_distribution<int> col(0, inflated.width() - 1), row(0, inflated.height() - 1);
  auto freePose = [&](Pose2D& pose)
  {
    for (int attempt = 0; attempt < 1000; ++attempt)
    {
      const CellIndex cell{col(random), row(random)};
      if (inflated.at(cell) != kFreeCell)
        continue;
      inflated.cellCenter(cell, pose.x, pose.y);
      pose.theta = std::uniform_real_distribution<double>(-M_PI, M_PI)(random);
      return true;
    }
    return false;
  };
  std::map<std::string, int> counts, broken_counts, segment_counts;
  std::map<double, int> stretch_counts;
  double worst_step = 0.0, step_sum = 0.0, worst_time = 0.0, baseline_step_sum = 0.0;
  int baseline_matched = 0;
  int steps = 0;
  for (int plans = 0, attempt = 0; plans < kPlansPerMap && attempt < 200; ++attempt)
  {
    Pose2D start, goal, other;
    if (!freePose(start) || !freePose(goal) || !freePose(other))
      continue;
    const PlanResult plan = planner.plan(start, goal);
    if (!plan.success || plan.length < 1.0)
      continue;
    ++plans;
    const SplineTrajectory old =
        fitCollisionFreeTrajectory(densifyWaypoints(points(plan), kDefaultKnotSpacing), goal.theta,
                                   limits, inflated, corner_check)
            .trajectory;
    for (double t = kHandoverPeriod; t < old.duration() - kHandoverPeriod; t += kHandoverPeriod)
    {
      const TrajectoryPoint reference = old.evaluate(t);
      if (reference.linear_speed < kMinHandoverSpeed)
        continue;
      const Pose2D from{reference.position.x(), reference.position.y(), reference.heading};
      for (const char* kind : {"same_goal", "new_goal"})
      {
        const Pose2D& to = std::string(kind) == "same_goal" ? goal : other;
        const PlanResult replan = planner.plan(from, to);
        if (!replan.success || replan.waypoints.size() < 2)
          continue;
        const Outcome outcome =
            handOver(reference, points(replan), to.theta, limits, inflated, corner_check);
        ++counts[outcome.result];
        ++totals[outcome.result];
        if (outcome.result == "matched")
          ++stretch_counts[outcome.first_stretch];
        else if (outcome.result != "not_handed_over")
        {
          ++broken_counts[outcome.broken];
          ++segment_counts[outcome.segment <= 1   ? "first (split by the free knot)"
                           : outcome.segment == 2 ? "second"
                                                  : "later"];
        }
        if (outcome.result != "not_handed_over")
        {
          worst_step = std::max(worst_step, outcome.step);
          worst_time = std::max(worst_time, outcome.match_time);
          baseline_matched += outcome.first_candidate ? 1 : 0;
          baseline_step_sum += outcome.first_candidate_step;
          step_sum += outcome.step;
          ++steps;
        }
        csv << name << ',' << plans << ',' << t << ',' << kind << ',' << outcome.result << ','
            << outcome.broken << ',' << outcome.segment << ',' << outcome.ratio << ','
            << outcome.step << ',' << outcome.step_along << ',' << outcome.step_across << ','
            << outcome.first_duration << ',' << outcome.share << ',' << outcome.first_stretch << ','
            << reference.linear_speed << ',' << reference.acceleration.norm() << ','
            << outcome.match_time << ',' << outcome.first_candidate << ','
            << outcome.first_candidate_step << '\n';
      }
    }
  }
  std::printf("\n%s: %d plans, hand-overs every %.2f s\n", name.c_str(), kPlansPerMap,
              kHandoverPeriod);
  for (const auto& [result, count] : counts)
    std::printf("  %-16s %5d\n", result.c_str(), count);
  for (const auto& [broken, count] : broken_counts)
    std::printf("  limit broken: %-28s %5d\n", broken.c_str(), count);
  for (const auto& [stretch, count] : stretch_counts)
    std::printf("  matched with the first segment x %.2f: %5d\n", stretch, count);
  for (const auto& [segment, count] : segment_counts)
    std::printf("  worst segment: %-30s %5d\n", segment.c_str(), count);
  if (steps > 0)
    std::printf(
        "  acceleration step at the hand-over: mean %.3f, max %.3f m/s^2\n"
        "  baseline (the first candidate alone): matched %d, mean step %.3f m/s^2\n",
        step_sum / steps, worst_step, baseline_matched, baseline_step_sum / steps);
  std::printf("  matchStartAcceleration() wall time: max %.1f ms\n", 1e3 * worst_time);
}
}  // namespace

int main(int argc, char** argv)
{
  const CsvOutput csv(argc, argv);
  std::ofstream handover_csv =
      csv.open("handover",
               "map,plan,time,kind,result,broken,segment,ratio,step,step_along,step_across,"
               "first_duration,share,first_stretch,speed,acceleration,match_time,first_candidate,"
               "first_candidate_step");
  std::vector<std::string> maps(argv + 1, argv + argc);
  if (maps.empty())
    maps.push_back(std::string(PACKAGE_SOURCE_DIR) + "/maps/default.yaml");
  std::map<std::string, int> totals;
  for (const std::string& map_file : maps)
    benchMap(map_file, handover_csv, totals);
  std::printf("\nall maps:\n");
  for (const auto& [result, count] : totals)
    std::printf("  %-16s %5d\n", result.c_str(), count);
  return 0;
}
