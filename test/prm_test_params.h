/// \file
/// The roadmap of the planner's gtests: small and seeded, so that each test plans on the same
/// graph in milliseconds.
#pragma once

#include "diff_drive_nav/planning/prm_planner.h"

namespace diff_drive_nav
{
inline PrmParams testParams()
{
  PrmParams params;
  params.num_samples = 300;
  params.max_samples = 2400;
  params.max_neighbors = 12;
  params.seed = 3;
  return params;
}

}  // namespace diff_drive_nav
