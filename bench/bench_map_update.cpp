// bench_map_update: measures and prints; asserts nothing.
//
//   bench_map_update BENCHMARK_DIR [--quick] [--maps A,B] [--steps N] [--csv DIR]
//
// The roadmap following a growing map, as in an exploration with the mapping localizer: a
// map_server map (willow, nav2_depot) is revealed progressively by a simulated laser (360
// beams, 6 m) into a LogOddsMap at the localizer's settings (0.05 m, a 10 m square that grows
// by 2 m when a ray leaves it), along a seeded walk between random goals of the true map
// (each goal's path on a PRM of the true map, scans every 0.1 m). After each metre of walk,
// one map update: on the same map in the same run, PrmPlanner::updateMap() of the planner
// that followed every update before, against a PrmPlanner built anew (construction +
// buildRoadmap), each timed in thread CPU; then the same seeded queries between admissible
// points of the known map on both (solved share, length ratio). Per-step rows in
// DIR/map_update_steps.csv.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "bench_csv.h"
#include "diff_drive_nav/core/cpu_time.h"
#include "diff_drive_nav/core/laser_scanner.h"
#include "diff_drive_nav/core/log_odds_map.h"
#include "diff_drive_nav/core/obstacles.h"
#include "diff_drive_nav/io/map_loader.h"
#include "diff_drive_nav/planning/prm_planner.h"

namespace diff_drive_nav
{
namespace
{
constexpr double kStepLength = 1.0;   ///< Walk between two map updates [m] (about 2 s of drive)
constexpr double kScanSpacing = 0.1;  ///< Walk between two scans [m]
constexpr int kQueriesPerStep = 10;
constexpr int kGoalTries = 200;  ///< Random goals tried for one that the true map's PRM reaches

double quantile(std::vector<double> values, double q)
{
  if (values.empty())
    return std::nan("");
  std::sort(values.begin(), values.end());
  return values[static_cast<std::size_t>(std::round(q * (values.size() - 1)))];
}

struct MapCase
{
  std::string name;
  std::string yaml;  ///< Under BENCHMARK_DIR/mapserver
};

/// Admissible points of a planner's map, drawn uniformly over its cells.
bool randomAdmissible(const PrmPlanner& planner, std::mt19937& random, Point2D& point)
{
  const OccupancyGrid& grid = planner.inflatedMap();
  std::uniform_int_distribution<int> col(0, grid.width() - 1), row(0, grid.height() - 1);
  for (int tries = 0; tries < 10000; ++tries)
  {
    const CellIndex cell{col(random), row(random)};
    if (grid.at(cell) != kFreeCell)
      continue;
    double x, y;
    grid.cellCenter(cell, x, y);
    if (planner.isAdmissible({x, y}))
    {
      point = {x, y};
      return true;
    }
  }
  return false;
}

/// The walk: straight pieces along PRM paths of the true map between random goals.
class Walk
{
public:
  Walk(const PrmPlanner& true_planner, std::mt19937& random, const Point2D& start)
      : planner_(const_cast<PrmPlanner&>(true_planner)), random_(random), position_(start)
  {
  }

  /// Moves `length` along the walk, calling visit(pose) every kScanSpacing.
  template <typename Visit>
  void advance(double length, Visit&& visit)
  {
    double left = length;
    while (left > 1e-9)
    {
      if (next_ >= path_.size() && !newGoal())
        return;
      const Point2D& target = path_[next_];
      const double dx = target.x - position_.x, dy = target.y - position_.y;
      const double to_target = std::hypot(dx, dy);
      const double heading = std::atan2(dy, dx);
      const double piece = std::min({left, to_target, kScanSpacing - since_scan_});
      if (to_target > 1e-9)
      {
        position_.x += piece * dx / to_target;
        position_.y += piece * dy / to_target;
      }
      left -= piece;
      since_scan_ += piece;
      if (to_target - piece <= 1e-9)
        ++next_;
      if (since_scan_ >= kScanSpacing - 1e-9)
      {
        since_scan_ = 0.0;
        visit(Pose2D{position_.x, position_.y, heading});
      }
    }
  }

private:
  bool newGoal()
  {
    for (int tries = 0; tries < kGoalTries; ++tries)
    {
      Point2D goal;
      if (!randomAdmissible(planner_, random_, goal))
        return false;
      const PlanResult result =
          planner_.plan({position_.x, position_.y, 0.0}, {goal.x, goal.y, 0.0});
      if (!result.success || result.waypoints.size() < 2)
        continue;
      path_.clear();
      for (std::size_t i = 1; i < result.waypoints.size(); ++i)
        path_.push_back({result.waypoints[i].x, result.waypoints[i].y});
      next_ = 0;
      return true;
    }
    return false;
  }

  PrmPlanner& planner_;
  std::mt19937& random_;
  Point2D position_;
  std::vector<Point2D> path_;
  std::size_t next_ = 0;
  double since_scan_ = 0.0;
};

struct Figures
{
  std::vector<double> update_cpu, rebuild_cpu, ratio, length_ratio;
  std::vector<double> query_update_cpu, query_rebuild_cpu;  ///< Per step, all its queries
  int solved_update = 0, solved_rebuild = 0, queries = 0, connected = 0, rebuilt_steps = 0;
};

void runMap(const MapCase& map_case, const std::string& benchmark_dir, int steps,
            std::ofstream& csv)
{
  const OccupancyGrid truth = loadMapYaml(benchmark_dir + "/mapserver/" + map_case.yaml);
  InflationParams inflation;       // the default robot (robot.yaml's radius, safety margin)
  inflation.allow_unknown = true;  // as prm_planner in mapping mode
  const PrmParams prm;             // config/prm_planner.yaml
  InflationParams true_inflation = inflation;
  true_inflation.allow_unknown = false;
  PrmPlanner true_planner(truth, true_inflation, prm);
  true_planner.buildRoadmap();

  std::mt19937 random(1);
  Point2D start;
  if (!randomAdmissible(true_planner, random, start))
    return;
  Walk walk(true_planner, random, start);
  LogOddsMap known(LogOddsMapParams{});
  LaserScanParams laser_params;
  laser_params.range_noise = 0.0;
  LaserScanner laser(laser_params, 1);
  RangeScan scan;
  scan.angle_min = laser_params.angleMin();
  scan.angle_increment = laser_params.angleIncrement();
  scan.range_min = laser_params.range_min;
  scan.range_max = laser_params.range_max;
  const ObstacleSet no_obstacles;
  const auto insert_scan = [&](const Pose2D& pose)
  {
    scan.ranges = laser.scan(pose, &truth, 65, no_obstacles);
    known.insert(toScanPoints(scan, Pose2D{}), pose);
  };
  insert_scan({start.x, start.y, 0.0});

  std::unique_ptr<PrmPlanner> following;
  Figures figures;
  std::mt19937 query_random(7);
  for (int step = 0; step < steps; ++step)
  {
    walk.advance(kStepLength, insert_scan);
    const OccupancyGrid grid = known.toOccupancyGrid();
    MapUpdateStats stats;
    double update_cpu = 0.0;
    if (!following)
    {
      following = std::make_unique<PrmPlanner>(grid, inflation, prm);
      following->buildRoadmap();
      continue;  // the first map has nothing to follow
    }
    double begin = threadCpuSeconds();
    stats = following->updateMap(grid);
    update_cpu = threadCpuSeconds() - begin;
    begin = threadCpuSeconds();
    PrmPlanner rebuilt(grid, inflation, prm);
    rebuilt.buildRoadmap();
    const double rebuild_cpu = threadCpuSeconds() - begin;
    const std::size_t rebuilt_nodes = rebuilt.roadmapNodes().size();

    int solved_update = 0, solved_rebuild = 0, connected = 0;
    double query_cpu_update = 0.0, query_cpu_rebuild = 0.0;
    std::vector<double> length_ratios;
    for (int q = 0; q < kQueriesPerStep; ++q)
    {
      Point2D a, b;
      if (!randomAdmissible(rebuilt, query_random, a) ||
          !randomAdmissible(rebuilt, query_random, b))
        break;
      if (!rebuilt.areConnected(a, b))
        continue;
      ++connected;
      double query_begin = threadCpuSeconds();
      const PlanResult on_update = following->plan({a.x, a.y, 0.0}, {b.x, b.y, 0.0});
      query_cpu_update += threadCpuSeconds() - query_begin;
      query_begin = threadCpuSeconds();
      const PlanResult on_rebuild = rebuilt.plan({a.x, a.y, 0.0}, {b.x, b.y, 0.0});
      query_cpu_rebuild += threadCpuSeconds() - query_begin;
      solved_update += on_update.success;
      solved_rebuild += on_rebuild.success;
      if (on_update.success && on_rebuild.success && on_rebuild.length > 0.0)
        length_ratios.push_back(on_update.length / on_rebuild.length);
    }
    figures.update_cpu.push_back(update_cpu);
    figures.rebuild_cpu.push_back(rebuild_cpu);
    figures.ratio.push_back(update_cpu / rebuild_cpu);
    figures.query_update_cpu.push_back(query_cpu_update);
    figures.query_rebuild_cpu.push_back(query_cpu_rebuild);
    figures.length_ratio.insert(figures.length_ratio.end(), length_ratios.begin(),
                                length_ratios.end());
    figures.solved_update += solved_update;
    figures.solved_rebuild += solved_rebuild;
    figures.connected += connected;
    figures.rebuilt_steps += stats.rebuilt;
    csv << map_case.name << "," << step << "," << grid.width() << "," << grid.height() << ","
        << stats.changed_cells << "," << stats.affected_cells << "," << stats.free_cells << ","
        << stats.rebuilt << "," << update_cpu << "," << stats.map_seconds << ","
        << stats.roadmap_seconds << "," << rebuild_cpu << "," << following->roadmapNodes().size()
        << "," << rebuilt_nodes << "," << stats.kept_nodes << "," << stats.removed_nodes << ","
        << stats.added_nodes << "," << connected << "," << solved_update << "," << solved_rebuild
        << "," << quantile(length_ratios, 0.5) << "," << query_cpu_update << ","
        << query_cpu_rebuild << "\n";
    std::printf(
        "  step %3d  %4d x %4d  changed %6zu  affected %6zu / %6zu free%s  update %.3f s "
        "(map %.3f + roadmap %.3f)  rebuild %.3f s  nodes %zu / %zu  solved %d/%d/%d  queries "
        "%.3f / %.3f s\n",
        step, grid.width(), grid.height(), stats.changed_cells, stats.affected_cells,
        stats.free_cells, stats.rebuilt ? " REBUILT" : "", update_cpu, stats.map_seconds,
        stats.roadmap_seconds, rebuild_cpu, following->roadmapNodes().size(), rebuilt_nodes,
        solved_update, solved_rebuild, connected, query_cpu_update, query_cpu_rebuild);
    std::fflush(stdout);
  }
  std::printf(
      "%s: %zu updates (%d rebuilt in full by updateMap), thread CPU [s]:\n"
      "  updateMap      median %.3f  p95 %.3f  max %.3f\n"
      "  full rebuild   median %.3f  p95 %.3f  max %.3f\n"
      "  update / rebuild per step: median %.3f  p95 %.3f\n"
      "  the step's %d queries [s]: on the updated roadmap median %.3f p95 %.3f, on the rebuilt "
      "one median %.3f p95 %.3f\n"
      "  connected queries solved: updated roadmap %d/%d, rebuilt %d/%d\n"
      "  length updated / rebuilt: median %.4f  p95 %.4f  max %.4f  min %.4f (%zu pairs)\n",
      map_case.name.c_str(), figures.update_cpu.size(), figures.rebuilt_steps,
      quantile(figures.update_cpu, 0.5), quantile(figures.update_cpu, 0.95),
      quantile(figures.update_cpu, 1.0), quantile(figures.rebuild_cpu, 0.5),
      quantile(figures.rebuild_cpu, 0.95), quantile(figures.rebuild_cpu, 1.0),
      quantile(figures.ratio, 0.5), quantile(figures.ratio, 0.95), kQueriesPerStep,
      quantile(figures.query_update_cpu, 0.5), quantile(figures.query_update_cpu, 0.95),
      quantile(figures.query_rebuild_cpu, 0.5), quantile(figures.query_rebuild_cpu, 0.95),
      figures.solved_update, figures.connected, figures.solved_rebuild, figures.connected,
      quantile(figures.length_ratio, 0.5), quantile(figures.length_ratio, 0.95),
      quantile(figures.length_ratio, 1.0), quantile(figures.length_ratio, 0.0),
      figures.length_ratio.size());
}
}  // namespace
}  // namespace diff_drive_nav

int main(int argc, char** argv)
{
  using namespace diff_drive_nav;
  const CsvOutput csv_output(argc, argv);
  const bool quick = takeFlag(argc, argv, "--quick");
  std::vector<MapCase> maps{{"willow", "willow/willow-2010-02-18-0.10.yaml"},
                            {"nav2_depot", "nav2_depot/depot.yaml"}};
  int steps = quick ? 15 : 60;
  std::string only;
  std::vector<std::string> rest;
  for (int i = 1; i < argc; ++i)
  {
    const std::string arg = argv[i];
    if (arg == "--maps" && i + 1 < argc)
      only = argv[++i];
    else if (arg == "--steps" && i + 1 < argc)
      steps = std::stoi(argv[++i]);
    else
      rest.push_back(arg);
  }
  if (rest.size() != 1)
  {
    std::fprintf(stderr,
                 "usage: bench_map_update BENCHMARK_DIR [--quick] [--maps A,B] [--steps N] "
                 "[--csv DIR]\n");
    return 2;
  }
  std::ofstream csv = csv_output.open(
      "map_update_steps",
      "map,step,width,height,changed_cells,affected_cells,free_cells,rebuilt,update_cpu,"
      "update_map_cpu,update_roadmap_cpu,rebuild_cpu,nodes_updated,nodes_rebuilt,kept_nodes,"
      "removed_nodes,added_nodes,connected_queries,solved_updated,solved_rebuilt,"
      "length_ratio_median,query_cpu_updated,query_cpu_rebuilt");
  for (const MapCase& map_case : maps)
  {
    if (!only.empty() && ("," + only + ",").find("," + map_case.name + ",") == std::string::npos)
      continue;
    runMap(map_case, rest[0], steps, csv);
  }
  return 0;
}
