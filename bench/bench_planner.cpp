// bench_planner: measures and prints; asserts nothing. Two modes:
//
//   bench_planner BENCHMARK_DIR [num_samples] [max_neighbors] [max_simplify_rounds]
// the PRM on the Moving AI map AR0500SR with a point robot (radius 0), against the optimal
// any-angle lengths of Anya (results/anya_AR0500SR_result.csv) and, in the same run on the same
// queries, an 8-connected grid A* as the time and length baseline.
//
//   bench_planner BENCHMARK_DIR --suite [--quick] [--no-ompl] [--no-reference] [--csv DIR]
//                 [--maps A,B]
// every Moving AI map with a fixed subset of its .scen queries (point robot) and the three
// map_server maps with sampled queries (default robot): the PRM, grid A* and OMPL's stock
// og::PRM (default settings, a time budget per query) on the same queries; per-query rows in
// DIR/planner_queries.csv, roadmap build times in DIR/planner_roadmaps.csv (see suite below).
// The suite also runs the generated narrow-passage maps (narrow_maps.h); --no-ompl leaves og::PRM
// out (a quick look at the package's planner and A*); --maps runs only the named maps. On
// point-robot maps the lengths are also compared with the exact any-angle optimum
// (any_angle_reference.h); --no-reference leaves it out (its search is most of a run's time,
// which hides the queries in a profile).
//
// BENCHMARK_DIR is the third-party folder with movingai/ and mapserver/ (see CMake's
// benchmark_dir).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <queue>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench_csv.h"
#include "diff_drive_nav/io/map_loader.h"
#include "diff_drive_nav/planning/prm_planner.h"
#include "grid_astar.h"
#include "planner_suite.h"

namespace diff_drive_nav
{
namespace
{
/// How far inside its cell a query point is put: Anya's points are cell corners, which belong
/// to four cells; the start or goal cell is the one the scenario names [cells].
constexpr double kCornerInset = 1e-4;

/// Queries whose length exceeds the optimum by more than this factor are listed.
constexpr double kReportedDetour = 1.1;

struct Query
{
  int start_x, start_y, goal_x, goal_y;  ///< Moving AI cells: x right, y down from the top
  double octile_length;                  ///< The scenario's 8-connected optimum [cells]
  double anya_length;                    ///< Optimal any-angle length, corner to corner [cells]
};

std::vector<Query> readQueries(const std::string& scen_path, const std::string& anya_path)
{
  std::ifstream scen(scen_path), anya(anya_path);
  if (!scen || !anya)
    throw std::invalid_argument("cannot open " + (scen ? anya_path : scen_path));
  std::string line;
  std::getline(scen, line);  // version 1
  std::getline(anya, line);  // the CSV header
  std::vector<Query> queries;
  while (std::getline(scen, line))
  {
    std::istringstream fields(line);
    std::string bucket, map_name, width, height;
    Query q{};
    fields >> bucket >> map_name >> width >> height >> q.start_x >> q.start_y >> q.goal_x >>
        q.goal_y >> q.octile_length;
    if (!fields || !std::getline(anya, line))
      break;
    // exp;alg;time;runt_micro;expanded;generated;heapops;start;target;gridcost;length;map;
    std::vector<std::string> columns;
    std::istringstream csv(line);
    for (std::string column; std::getline(csv, column, ';');)
      columns.push_back(column);
    q.anya_length = columns.size() > 10 ? std::stod(columns[10]) : 0.0;
    queries.push_back(q);
  }
  return queries;
}

double median(std::vector<double> values)
{
  if (values.empty())
    return NAN;
  std::sort(values.begin(), values.end());
  const std::size_t middle = values.size() / 2;
  return values.size() % 2 ? values[middle] : 0.5 * (values[middle - 1] + values[middle]);
}

double seconds(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b)
{
  return std::chrono::duration<double>(b - a).count();
}

int runAnya(int argc, char** argv)
{
  const std::string folder = std::string(argv[1]) + "/movingai/";
  PrmParams params;
  params.num_samples = argc > 2 ? std::stoi(argv[2]) : 2000;
  params.max_neighbors = argc > 3 ? std::stoi(argv[3]) : 15;
  params.max_simplify_rounds = argc > 4 ? std::stoi(argv[4]) : params.max_simplify_rounds;
  params.max_samples = std::max(params.max_samples, 16 * params.num_samples);
  const InflationParams point_robot{0.0, false, 65, 0.0, false};  // zero clearance, as Anya

  const OccupancyGrid grid = loadMovingAiMap(folder + "AR0500SR.map");
  const std::vector<Query> queries =
      readQueries(folder + "AR0500SR.map.scen", folder + "results/anya_AR0500SR_result.csv");
  const int height = grid.height();

  const auto build_begin = std::chrono::steady_clock::now();
  PrmPlanner planner(grid, point_robot, params);
  planner.buildRoadmap();
  const double build_time = seconds(build_begin, std::chrono::steady_clock::now());
  // The same roadmap (same seed) without the shortcut: the query's graph-search share.
  PrmParams raw_params = params;
  raw_params.simplify_path = false;
  PrmPlanner raw_planner(grid, point_robot, raw_params);
  raw_planner.buildRoadmap();

  std::vector<double> raw_ratios, raw_times;
  std::vector<double> prm_ratios, prm_times, astar_ratios, astar_times, astar_octile_errors;
  int solvable = 0, solved = 0, grown = 0;
  for (const Query& q : queries)
  {
    if (q.anya_length <= 0.0)
      continue;  // start == goal or no path
    ++solvable;
    // Anya's point (x, y) is the top-left corner of cell (x, y); in the grid (y up) that is
    // (x, height - y), nudged into the cell.
    const Pose2D start{q.start_x + kCornerInset, height - q.start_y - kCornerInset, 0.0};
    const Pose2D goal{q.goal_x + kCornerInset, height - q.goal_y - kCornerInset, 0.0};
    const auto prm_begin = std::chrono::steady_clock::now();
    const PlanResult result = planner.plan(start, goal);
    prm_times.push_back(seconds(prm_begin, std::chrono::steady_clock::now()));
    grown += result.roadmap_growths;
    if (result.roadmap_growths > 0)
      std::cout << "grown " << result.roadmap_growths << " times to " << result.roadmap_nodes
                << " nodes for (" << q.start_x << ", " << q.start_y << ") -> (" << q.goal_x << ", "
                << q.goal_y << ")\n";
    if (result.success)
    {
      ++solved;
      prm_ratios.push_back(result.length / q.anya_length);
      if (result.length / q.anya_length > kReportedDetour)
        std::cout << "detour " << result.length / q.anya_length << " for (" << q.start_x << ", "
                  << q.start_y << ") -> (" << q.goal_x << ", " << q.goal_y << ")\n";
    }
    else
    {
      std::cout << "unsolved: (" << q.start_x << ", " << q.start_y << ") -> (" << q.goal_x << ", "
                << q.goal_y << "): " << result.failure_reason << "\n";
    }

    const auto raw_begin = std::chrono::steady_clock::now();
    const PlanResult raw = raw_planner.plan(start, goal);
    raw_times.push_back(seconds(raw_begin, std::chrono::steady_clock::now()));
    if (raw.success)
      raw_ratios.push_back(raw.length / q.anya_length);

    const auto astar_begin = std::chrono::steady_clock::now();
    const double astar_length =
        gridAStar(grid, {q.start_x, height - 1 - q.start_y}, {q.goal_x, height - 1 - q.goal_y});
    astar_times.push_back(seconds(astar_begin, std::chrono::steady_clock::now()));
    astar_ratios.push_back(astar_length / q.anya_length);
    astar_octile_errors.push_back(std::abs(astar_length - q.octile_length));
  }

  const double prm_query = median(prm_times);
  const double astar_query = median(astar_times);
  std::cout << std::fixed << std::setprecision(4) << "AR0500SR (320 x 320), point robot, "
            << solvable << " solvable queries\n"
            << "PRM: num_samples " << params.num_samples << ", max_neighbors "
            << params.max_neighbors << ", seed " << params.seed << ", simplify_path on, "
            << params.max_simplify_rounds << " rounds\n"
            << "  roadmap build          " << build_time << " s (" << planner.roadmapNodes().size()
            << " nodes after the run, " << grown << " growths)\n"
            << "  solved                 " << solved << " / " << solvable << " ("
            << 100.0 * solved / std::max(1, solvable) << " %)\n"
            << "  length / Anya optimum  median " << median(prm_ratios) << ", worst "
            << (prm_ratios.empty() ? NAN : *std::max_element(prm_ratios.begin(), prm_ratios.end()))
            << "\n"
            << "  median query           " << prm_query * 1e3 << " ms\n"
            << "PRM without simplify_path (same roadmap):\n"
            << "  length / Anya optimum  median " << median(raw_ratios) << "\n"
            << "  median query           " << median(raw_times) * 1e3 << " ms\n"
            << "grid A* (8-connected, no corner cutting), same queries:\n"
            << "  length / Anya optimum  median " << median(astar_ratios) << ", worst "
            << *std::max_element(astar_ratios.begin(), astar_ratios.end())
            << "  (|A* - scen octile| max "
            << *std::max_element(astar_octile_errors.begin(), astar_octile_errors.end()) << ")\n"
            << "  median query           " << astar_query * 1e3 << " ms\n"
            << "ratio: median A* query / median PRM query = " << astar_query / prm_query << "\n";
  return 0;
}

int run(int argc, char** argv)
{
  const CsvOutput csv(argc, argv);
  const bool suite = takeFlag(argc, argv, "--suite");
  const bool quick = takeFlag(argc, argv, "--quick");
  const bool no_ompl = takeFlag(argc, argv, "--no-ompl");
  const bool no_reference = takeFlag(argc, argv, "--no-reference");
  std::string maps;
  for (int i = 1; i + 1 < argc; ++i)
    if (std::string(argv[i]) == "--maps")
    {
      maps = argv[i + 1];
      for (int k = i; k + 2 <= argc; ++k)
        argv[k] = argv[k + 2];
      argc -= 2;
      break;
    }
  if (argc < 2)
  {
    std::cerr
        << "usage: bench_planner BENCHMARK_DIR [num_samples] [max_neighbors] "
           "[max_simplify_rounds]\n"
           "       bench_planner BENCHMARK_DIR --suite [--quick] [--no-ompl] [--no-reference] "
           "[--csv DIR] [--maps A,B]\n";
    return 1;
  }
  if (!suite)
    return runAnya(argc, argv);
  SuiteSize size = quick ? SuiteSize::quick() : SuiteSize::full();
  if (no_ompl)
    size.ompl_budget = 0.0;
  size.maps = maps;
  size.with_reference = !no_reference;
  runSuite(argv[1], size, csv);
  return 0;
}
}  // namespace
}  // namespace diff_drive_nav

int main(int argc, char** argv)
{
  try
  {
    return diff_drive_nav::run(argc, argv);
  }
  catch (const std::exception& error)
  {
    std::cerr << "bench_planner: " << error.what() << "\n";
    return 1;
  }
}
