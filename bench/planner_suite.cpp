// bench_planner --suite: on every map of the third-party folder, the same queries go to
//   prm    : this package's PrmPlanner (one roadmap per map, built once and reused; shortcut on),
//   astar  : the 8-connected octile grid A* on the same configuration space (the planner's
//            inflated map), which is the octile optimum there,
//   ompl   : OMPL's stock og::PRM with its default settings, one roadmap per map kept across
//            the queries (clearQuery), stopped at its first solution or at a time budget; it
//            checks states and motions with the package's grid checks, so all three planners
//            see the same obstacles.
// Moving AI maps: a point robot on the raw grid (as the .scen and Anya optima assume), a fixed
// evenly spaced subset of the solvable .scen lines; on AR0500SR the points are Anya's cell
// corners (nudged into the named cell) and the lengths are also compared with Anya's optimum.
// map_server maps: the default robot (robot_radius, safety_margin of config/), start and goal
// drawn from the free cells of the inflated map with a fixed seed, kept when A* connects them.
// Generated maps (narrow_maps.h, fixed seeds): mazes with corridors of 1, 2 and 4 cells and
// rooms with 1-cell doors and random obstacles (20 %, 30 %) for a point robot at 1 m cells;
// robot-sized variants at 0.05 m with the default robot (corridors and doors 1, 2 and 4 cells wider
// than the robot's clearance diameter); sampled queries as on the map_server maps.
#include "planner_suite.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <memory>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <ompl/base/MotionValidator.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "any_angle_reference.h"
#include "diff_drive_nav/core/cpu_time.h"
#include "diff_drive_nav/io/map_loader.h"
#include "diff_drive_nav/planning/prm_planner.h"
#include "grid_astar.h"
#include "narrow_maps.h"

namespace diff_drive_nav
{
namespace
{
namespace ob = ompl::base;
namespace og = ompl::geometric;

const char* const kMovingAiMaps[] = {"arena2",       "rmtst01",      "8room_000", "random512-10-0",
                                     "Berlin_0_512", "maze512-32-9", "AR0500SR"};
const char* const kMapServerMaps[] = {
    "turtlebot3_world/map.yaml", "willow/willow-2010-02-18-0.10.yaml", "nav2_depot/depot.yaml"};

/// Anya's points are cell corners, which belong to four cells; the query's point is nudged
/// this far into the cell the scenario names [cells].
constexpr double kCornerInset = 1e-4;
constexpr unsigned kQuerySeed = 1;  ///< Sampled map_server queries
constexpr unsigned kOmplSeed = 1;   ///< OMPL's global random generator
/// Moving AI maps: the roadmap of the AR0500SR figures (bench_planner without --suite).
constexpr int kMovingAiSamples = 2000;

struct SuiteQuery
{
  int id;              ///< .scen data line (0-based) or sample number
  Pose2D start, goal;  ///< Map frame [m]
  CellIndex start_cell, goal_cell;
  double scen_octile = 0.0;  ///< The .scen's octile optimum [m], 0 for sampled queries
  double anya = 0.0;         ///< Anya's optimal any-angle length [m], 0 where none is known
};

/// The exact any-angle optimum (any_angle_reference.h) of a point-robot query [m], given a
/// path length known to be achievable [m] (it bounds the search); 0 when not a point robot.
double anyAngleOptimum(const AnyAngleReference* reference, const OccupancyGrid& grid,
                       const SuiteQuery& q, double known_length)
{
  if (reference == nullptr || !std::isfinite(known_length))
    return 0.0;
  Point2D a, b;
  grid.worldToGrid(q.start.x, q.start.y, a.x, a.y);
  grid.worldToGrid(q.goal.x, q.goal.y, b.x, b.y);
  const double cells = reference->shortest(a, b, known_length / grid.resolution() + 1e-6);
  return std::isfinite(cells) ? cells * grid.resolution() : 0.0;
}

struct SuiteMap
{
  std::string name, source;  ///< source: "movingai" or "mapserver"
  std::string folder;        ///< movingai: the folder of name.map.scen
  OccupancyGrid grid;
  InflationParams inflation;
  PrmParams prm;
  /// The exact any-angle optimum for a point robot; off on the 1024 x 1024 maps, where the
  /// reference's corner A* took minutes per query (maze1024_w4: over 2 min; their lengths are
  /// against A* only).
  bool with_reference = true;
};

struct Outcome
{
  bool success = false;
  double length = 0.0;    ///< [m]
  double time = 0.0;      ///< wall clock [s]
  double cpu_time = 0.0;  ///< CPU time of the process [s] (og::PRM's second thread included)
};

double secondsSince(std::chrono::steady_clock::time_point begin)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
}

std::vector<std::vector<std::string>> readRows(const std::string& path, char separator,
                                               int skipped_lines)
{
  std::ifstream file(path);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  for (int i = 0; i < skipped_lines && std::getline(file, line); ++i)
  {
  }
  while (std::getline(file, line))
  {
    std::vector<std::string> fields;
    std::istringstream stream(line);
    for (std::string field; std::getline(stream, field, separator);)
      fields.push_back(field);
    rows.push_back(fields);
  }
  return rows;
}

/// A point of a cell: its centre, or (corner) its top-left corner nudged into it.
Pose2D cellPoint(const OccupancyGrid& grid, const CellIndex& cell, bool corner)
{
  Pose2D point;
  grid.cellCenter(cell, point.x, point.y);
  if (corner)
  {
    point.x += (kCornerInset - 0.5) * grid.resolution();
    point.y += (0.5 - kCornerInset) * grid.resolution();
  }
  return point;
}

/// count .scen lines with a path, evenly spaced over the file (the same every run).
std::vector<SuiteQuery> scenQueries(const std::string& folder, const std::string& name,
                                    const OccupancyGrid& grid, int count)
{
  const auto scen = readRows(folder + name + ".map.scen", '\t', 1);
  const auto anya = readRows(folder + "results/anya_" + name + "_result.csv", ';', 1);
  std::vector<int> solvable;
  for (std::size_t i = 0; i < scen.size(); ++i)
    if (scen[i].size() >= 9 && std::stod(scen[i][8]) > 0.0)
      solvable.push_back(static_cast<int>(i));
  std::vector<SuiteQuery> queries;
  const int taken = std::min<int>(count, solvable.size());
  for (int k = 0; k < taken; ++k)
  {
    const int line = solvable[k * solvable.size() / taken];
    const auto& f = scen[line];
    const int height = grid.height();
    SuiteQuery q{line,
                 {},
                 {},
                 {std::stoi(f[4]), height - 1 - std::stoi(f[5])},
                 {std::stoi(f[6]), height - 1 - std::stoi(f[7])}};
    q.scen_octile = std::stod(f[8]) * grid.resolution();
    const bool with_anya = line < static_cast<int>(anya.size()) && anya[line].size() > 10;
    if (with_anya)
      q.anya = std::stod(anya[line][10]) * grid.resolution();
    q.start = cellPoint(grid, q.start_cell, with_anya);
    q.goal = cellPoint(grid, q.goal_cell, with_anya);
    queries.push_back(q);
  }
  return queries;
}

/// count start/goal pairs of free cells of the configuration space that A* connects.
std::vector<SuiteQuery> sampledQueries(const OccupancyGrid& space, int count)
{
  std::mt19937 random(kQuerySeed);
  std::uniform_int_distribution<int> col(0, space.width() - 1), row(0, space.height() - 1);
  const auto freeCell = [&]
  {
    for (;;)
    {
      const CellIndex cell{col(random), row(random)};
      if (space.at(cell) == kFreeCell)
        return cell;
    }
  };
  std::vector<SuiteQuery> queries;
  for (int attempt = 0; attempt < 50 * count && static_cast<int>(queries.size()) < count; ++attempt)
  {
    SuiteQuery q{attempt, {}, {}, freeCell(), freeCell()};
    if (std::isinf(gridAStar(space, q.start_cell, q.goal_cell)))
      continue;
    q.start = cellPoint(space, q.start_cell, false);
    q.goal = cellPoint(space, q.goal_cell, false);
    queries.push_back(q);
  }
  return queries;
}

/// OMPL's og::PRM, stock settings, on the package's collision checks.
class OmplPrm
{
public:
  OmplPrm(const PrmPlanner& ours, const OccupancyGrid& space)
  {
    auto state_space = std::make_shared<ob::RealVectorStateSpace>(2);
    ob::RealVectorBounds bounds(2);
    bounds.setLow(0, space.origin().x);
    bounds.setLow(1, space.origin().y);
    bounds.setHigh(0, space.origin().x + space.width() * space.resolution());
    bounds.setHigh(1, space.origin().y + space.height() * space.resolution());
    state_space->setBounds(bounds);
    info_ = std::make_shared<ob::SpaceInformation>(state_space);
    info_->setStateValidityChecker(
        [&space](const ob::State* state)
        {
          CellIndex cell;
          const auto* values = state->as<ob::RealVectorStateSpace::StateType>()->values;
          return space.worldToCell(values[0], values[1], cell) && space.at(cell) == kFreeCell;
        });
    info_->setMotionValidator(std::make_shared<SegmentValidator>(info_.get(), ours));
    info_->setup();
    // Stop at the first solution: what a caller of solve() gets without asking for more.
    objective_ = std::make_shared<ob::PathLengthOptimizationObjective>(info_);
    objective_->setCostThreshold(ob::Cost(std::numeric_limits<double>::infinity()));
    planner_ = std::make_shared<og::PRM>(info_);
  }

  Outcome solve(const Pose2D& start, const Pose2D& goal, double budget)
  {
    auto problem = std::make_shared<ob::ProblemDefinition>(info_);
    problem->setStartAndGoalStates(state(start), state(goal));
    problem->setOptimizationObjective(objective_);
    planner_->clearQuery();
    planner_->setProblemDefinition(problem);
    if (!planner_->isSetup())
      planner_->setup();
    Outcome outcome;
    const auto begin = std::chrono::steady_clock::now();
    const double cpu_begin = processCpuSeconds();
    const ob::PlannerStatus status = planner_->solve(ob::timedPlannerTerminationCondition(budget));
    outcome.time = secondsSince(begin);
    outcome.cpu_time = processCpuSeconds() - cpu_begin;
    outcome.success = status == ob::PlannerStatus::EXACT_SOLUTION;
    if (outcome.success)
      outcome.length = problem->getSolutionPath()->as<og::PathGeometric>()->length();
    return outcome;
  }

  unsigned milestones() const { return planner_->milestoneCount(); }

private:
  class SegmentValidator : public ob::MotionValidator
  {
  public:
    SegmentValidator(ob::SpaceInformation* info, const PrmPlanner& ours)
        : ob::MotionValidator(info), ours_(ours)
    {
    }
    bool checkMotion(const ob::State* a, const ob::State* b) const override
    {
      return ours_.isSegmentFree(point(a), point(b));
    }
    bool checkMotion(const ob::State* a, const ob::State* b,
                     std::pair<ob::State*, double>& last_valid) const override
    {
      if (checkMotion(a, b))
        return true;
      if (last_valid.first != nullptr)
        si_->copyState(last_valid.first, a);
      last_valid.second = 0.0;
      return false;
    }

  private:
    static Point2D point(const ob::State* state)
    {
      const auto* values = state->as<ob::RealVectorStateSpace::StateType>()->values;
      return {values[0], values[1]};
    }
    const PrmPlanner& ours_;
  };

  ob::ScopedState<> state(const Pose2D& pose) const
  {
    ob::ScopedState<> scoped(info_->getStateSpace());
    scoped[0] = pose.x;
    scoped[1] = pose.y;
    return scoped;
  }

  ob::SpaceInformationPtr info_;
  ob::OptimizationObjectivePtr objective_;
  std::shared_ptr<og::PRM> planner_;
};

Outcome runPrm(PrmPlanner& planner, const SuiteQuery& q)
{
  const auto begin = std::chrono::steady_clock::now();
  const double cpu_begin = processCpuSeconds();
  const PlanResult result = planner.plan(q.start, q.goal);
  return {result.success, result.length, secondsSince(begin), processCpuSeconds() - cpu_begin};
}

Outcome runAStar(const OccupancyGrid& space, const SuiteQuery& q)
{
  const auto begin = std::chrono::steady_clock::now();
  const double cpu_begin = processCpuSeconds();
  const double cells = gridAStar(space, q.start_cell, q.goal_cell);
  return {!std::isinf(cells), cells * space.resolution(), secondsSince(begin),
          processCpuSeconds() - cpu_begin};
}

const char* const kPlanners[] = {"prm", "astar", "ompl"};

/// The q-quantile (nearest rank) of the values; q = 1 is the largest.
double quantileOf(std::vector<double> values, double q)
{
  if (values.empty())
    return NAN;
  std::sort(values.begin(), values.end());
  const auto rank = static_cast<std::size_t>(std::ceil(q * values.size()));
  return values[std::min(values.size() - 1, rank > 0 ? rank - 1 : 0)];
}

double medianOf(std::vector<double> values)
{
  if (values.empty())
    return NAN;
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

/// Runs the three planners on one map's queries, writes their rows and prints a summary line
/// per planner (success, median length over A*'s, median time).
void benchMap(const SuiteMap& map, const SuiteSize& size, std::ostream& rows,
              std::ostream& roadmaps)
{
  const auto setup_begin = std::chrono::steady_clock::now();
  const double setup_cpu_begin = threadCpuSeconds();
  PrmPlanner planner(map.grid, map.inflation, map.prm);
  const double setup_time = secondsSince(setup_begin);
  const double setup_cpu = threadCpuSeconds() - setup_cpu_begin;
  const OccupancyGrid& space = planner.inflatedMap();
  const auto build_begin = std::chrono::steady_clock::now();
  const double build_cpu_begin = threadCpuSeconds();
  planner.buildRoadmap();
  const double build_time = secondsSince(build_begin);
  const double build_cpu = threadCpuSeconds() - build_cpu_begin;
  const std::size_t built_nodes = planner.roadmapNodes().size();
  const std::vector<SuiteQuery> queries =
      map.source == "movingai" ? scenQueries(map.folder, map.name, space, size.scen_queries)
                               : sampledQueries(space, size.sampled_queries);
  // (og::PRM is built even when it does not run: it costs nothing before solve().)
  OmplPrm ompl(planner, space);
  // The exact any-angle optimum of a point robot on the raw grid (the planner's own obstacles).
  const bool point_robot = map.inflation.robot_radius == 0.0 && map.inflation.safety_margin == 0.0;
  std::unique_ptr<AnyAngleReference> reference;
  if (point_robot && map.with_reference && size.with_reference)
    reference = std::make_unique<AnyAngleReference>(map.grid, map.inflation.occupied_threshold,
                                                    map.inflation.allow_unknown);
  double reference_time = 0.0;
  std::vector<double> ratios[3], times[3], octile_ratios, optimum_ratios[3], anya_check;
  int reference_solved = 0;
  int solved[3] = {0, 0, 0};
  for (const SuiteQuery& q : queries)
  {
    Outcome outcomes[3] = {runPrm(planner, q), runAStar(space, q), Outcome{}};
    if (size.ompl_budget > 0.0)
      outcomes[2] = ompl.solve(q.start, q.goal, size.ompl_budget);
    const auto optimum_begin = std::chrono::steady_clock::now();
    const double optimum =
        anyAngleOptimum(reference.get(), map.grid, q,
                        std::min(outcomes[0].success ? outcomes[0].length : INFINITY,
                                 outcomes[1].success ? outcomes[1].length : INFINITY));
    reference_time += secondsSince(optimum_begin);
    reference_solved += optimum > 0.0;
    if (optimum > 0.0 && q.anya > 0.0)
      anya_check.push_back(optimum / q.anya);
    for (int p = 0; p < 3; ++p)
    {
      if (p == 2 && size.ompl_budget <= 0.0)
        continue;
      const Outcome& o = outcomes[p];
      rows << map.name << ',' << map.source << ',' << q.id << ',' << kPlanners[p] << ','
           << o.success << ',' << o.length << ',' << outcomes[1].length << ',' << q.scen_octile
           << ',' << q.anya << ',' << o.time << ',' << optimum << ',' << o.cpu_time << '\n';
      solved[p] += o.success;
      times[p].push_back(o.cpu_time);
      if (o.success && outcomes[1].success)
        ratios[p].push_back(o.length / outcomes[1].length);
      if (o.success && optimum > 0.0)
        optimum_ratios[p].push_back(o.length / optimum);
    }
    if (outcomes[0].success && q.scen_octile > 0.0)
      octile_ratios.push_back(outcomes[0].length / q.scen_octile);
  }
  roadmaps << map.name << ",prm," << build_time << ',' << built_nodes << ','
           << planner.roadmapNodes().size() << ',' << build_cpu << ',' << setup_time << ','
           << setup_cpu << '\n';
  if (size.ompl_budget > 0.0)
    roadmaps << map.name << ",ompl,nan,0," << ompl.milestones() << ",nan,nan,nan\n";
  std::printf(
      "%s (%s, %d x %d, %zu queries): prm roadmap %zu nodes (%zu corners) in %.3f s (CPU %.3f "
      "s) after %.3f s (CPU %.3f s) of clearance and grid set-up (%zu after)\n",
      map.name.c_str(), map.source.c_str(), space.width(), space.height(), queries.size(),
      built_nodes, planner.cornerNodeCount(), build_time, build_cpu, setup_time, setup_cpu,
      planner.roadmapNodes().size());
  for (int p = 0; p < 3; ++p)
  {
    if (p == 2 && size.ompl_budget <= 0.0)
      continue;
    std::printf(
        "  %-5s solved %3d/%zu, length / A* median %.4f p95 %.4f worst %.4f, CPU time median "
        "%.3f ms\n",
        kPlanners[p], solved[p], queries.size(), medianOf(ratios[p]), quantileOf(ratios[p], 0.95),
        quantileOf(ratios[p], 1.0), 1e3 * medianOf(times[p]));
  }
  if (reference)
  {
    std::printf(
        "  exact any-angle optimum (visibility graph of %zu corners): %d/%zu queries, "
        "%.1f ms per query\n",
        reference->cornerCount(), reference_solved, queries.size(),
        1e3 * reference_time / std::max<std::size_t>(1, queries.size()));
    for (int p = 0; p < 3; ++p)
      if (!optimum_ratios[p].empty())
        std::printf("  %-5s length / optimum median %.4f p95 %.4f worst %.4f\n", kPlanners[p],
                    medianOf(optimum_ratios[p]), quantileOf(optimum_ratios[p], 0.95),
                    quantileOf(optimum_ratios[p], 1.0));
    if (!anya_check.empty())
      std::printf(
          "  optimum / Anya (which slips between diagonal cells) min %.4f median %.4f max "
          "%.4f\n",
          quantileOf(anya_check, 0.0), medianOf(anya_check), quantileOf(anya_check, 1.0));
  }
  if (!octile_ratios.empty())
    std::printf("  prm   length / .scen octile median %.4f worst %.4f\n", medianOf(octile_ratios),
                quantileOf(octile_ratios, 1.0));
  std::printf("  median A* query / median prm query (CPU time) %.2f\n",
              medianOf(times[1]) / medianOf(times[0]));
  std::fflush(stdout);
}

std::vector<SuiteMap> suiteMaps(const std::string& benchmark_dir)
{
  std::vector<SuiteMap> maps;
  const std::string movingai = benchmark_dir + "/movingai/";
  for (const char* name : kMovingAiMaps)
  {
    SuiteMap map{name,
                 "movingai",
                 movingai,
                 loadMovingAiMap(movingai + name + ".map"),
                 InflationParams{0.0, false, 65, 0.0, false},
                 PrmParams()};  // point robot
    map.prm.num_samples = kMovingAiSamples;
    map.prm.max_samples = 16 * kMovingAiSamples;
    maps.push_back(map);
  }
  // Generated narrow-passage maps, point robot at 1 m cells.
  const InflationParams point_robot{0.0, false, 65, 0.0, false};
  PrmParams generated_prm;
  generated_prm.num_samples = kMovingAiSamples;
  generated_prm.max_samples = 16 * kMovingAiSamples;
  for (int width : {1, 2, 4})
    maps.push_back({"maze_w" + std::to_string(width), "generated", "",
                    generateMaze(128 / (width + 1), width, 1.0, 10 + width), point_robot,
                    generated_prm});
  maps.push_back({"rooms_door1", "generated", "", generateRooms(8, 24, 1, 1.0, 21), point_robot,
                  generated_prm});
  // Random obstacles, denser than random512-10-0 (the 20 %; 30 % is near percolation).
  for (int percent : {20, 30})
    maps.push_back({"random_" + std::to_string(percent), "generated", "",
                    generateRandomObstacles(256, percent / 100.0, 1.0, 50 + percent), point_robot,
                    generated_prm});
  // 1024 x 1024 maps of the kinds (the build criterion: <= 0.3 s on 1024^2), point
  // robot at 1 m cells: a maze with 4-cell corridors (1021^2), 32 x 32 rooms with 2-cell
  // doors (1025^2), 10 % random obstacles.
  maps.push_back({"maze1024_w4", "generated", "", generateMaze(204, 4, 1.0, 104), point_robot,
                  generated_prm, false});
  maps.push_back({"rooms1024", "generated", "", generateRooms(32, 31, 2, 1.0, 124), point_robot,
                  generated_prm, false});
  maps.push_back({"random1024_10", "generated", "", generateRandomObstacles(1024, 0.1, 1.0, 110),
                  point_robot, generated_prm, false});
  // Robot-sized: the default robot at 0.05 m; passages 1, 2, 4 cells wider than 2 x 0.23 m.
  const InflationParams robot;
  const int diameter =
      static_cast<int>(std::ceil(2.0 * (robot.robot_radius + robot.safety_margin) / 0.05));
  for (int extra : {1, 2, 4})
    maps.push_back({"robot_maze_w" + std::to_string(extra), "generated", "",
                    generateMaze(240 / (diameter + extra + 1), diameter + extra, 0.05, 30 + extra),
                    robot, PrmParams()});
  maps.push_back({"robot_rooms_door1", "generated", "",
                  generateRooms(6, 40, diameter + 1, 0.05, 41), robot, PrmParams()});
  for (const char* yaml : kMapServerMaps)
  {
    const std::string path(yaml);
    maps.push_back({path.substr(0, path.find('/')), "mapserver", "",
                    loadMapYaml(benchmark_dir + "/mapserver/" + path), InflationParams(),
                    PrmParams()});
  }
  return maps;
}
}  // namespace

void runSuite(const std::string& benchmark_dir, const SuiteSize& size, const CsvOutput& csv)
{
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  ompl::RNG::setSeed(kOmplSeed);
  std::ofstream rows = csv.open("planner_queries",
                                "map,source,query,planner,success,length,astar_length,scen_octile,"
                                "anya,time,optimum,cpu_time");
  std::ofstream roadmaps = csv.open("planner_roadmaps",
                                    "map,planner,build_time,built_nodes,final_nodes,build_cpu,"
                                    "setup_time,setup_cpu");
  std::printf(
      "Planner suite: %d .scen queries per Moving AI map, %d sampled per map_server "
      "map, og::PRM budget %.2f s per query\n",
      size.scen_queries, size.sampled_queries, size.ompl_budget);
  for (const SuiteMap& map : suiteMaps(benchmark_dir))
    if (size.maps.empty() ||
        ("," + size.maps + ",").find("," + map.name + ",") != std::string::npos)
      benchMap(map, size, rows, roadmaps);
}
}  // namespace diff_drive_nav
