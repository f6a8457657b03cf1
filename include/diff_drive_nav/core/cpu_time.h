/// \file
/// CPU time, for the figures of a loaded machine: there the wall clock also counts the other
/// processes' turns (5-30x at load 10-40 on 2 cores) and varies; the CPU time counts only the
/// work measured.
#pragma once

#include <ctime>

namespace diff_drive_nav
{
/// CPU time of the calling thread [s] (a roadmap build's own cost).
inline double threadCpuSeconds()
{
  timespec now{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

/// CPU time of the process, all its threads [s] (a query's cost, og::PRM's threads included).
inline double processCpuSeconds()
{
  timespec now{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &now);
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}
}  // namespace diff_drive_nav
