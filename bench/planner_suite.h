/// \file
/// bench_planner --suite: the planner on every third-party map against its baselines, measured
/// in the same run on the same queries (see planner_suite.cpp).
#pragma once

#include <string>

#include "bench_csv.h"

namespace diff_drive_nav
{
/// How many queries and how much time; the same numbers give the same queries every run.
struct SuiteSize
{
  int scen_queries;            ///< Per Moving AI map: evenly spaced over its solvable .scen lines
  int sampled_queries;         ///< Per map_server map: random connected pairs, fixed seed
  double ompl_budget;          ///< og::PRM's time budget per query [s]; 0: og::PRM is not run
  std::string maps;            ///< Comma-separated map names to run (--maps); empty: every map
  bool with_reference = true;  ///< The exact any-angle optimum on point-robot maps

  static SuiteSize full() { return {200, 100, 2.0, "", true}; }
  static SuiteSize quick() { return {10, 10, 0.5, "", true}; }
};

/// Runs every map of benchmark_dir (movingai/*.map with their .scen, the three mapserver/
/// maps) and the generated narrow-passage maps (narrow_maps.h), prints a summary per map and writes
/// planner_queries.csv and planner_roadmaps.csv.
void runSuite(const std::string& benchmark_dir, const SuiteSize& size, const CsvOutput& csv);
}  // namespace diff_drive_nav
