/// \file
/// The benchmarks' optional machine-readable output: `--csv DIR` on the command line names a
/// folder; each table then also goes to DIR/<name>.csv, for bench/report.py (BENCHMARKS.md and
/// its plots). Without `--csv` the streams are closed and writing to them does nothing, so a
/// benchmark writes its rows unconditionally.
#pragma once

#include <fstream>
#include <string>
#include <vector>

namespace diff_drive_nav
{
class CsvOutput
{
public:
  /// Takes `--csv DIR` out of the arguments (argc and argv are updated, the rest keep their
  /// order).
  CsvOutput(int& argc, char** argv)
  {
    int kept = 1;
    for (int i = 1; i < argc; ++i)
    {
      if (std::string(argv[i]) == "--csv" && i + 1 < argc)
        folder_ = argv[++i];
      else
        argv[kept++] = argv[i];
    }
    argc = kept;
  }

  /// DIR/name.csv with its header line written, or a closed stream without `--csv`.
  std::ofstream open(const std::string& name, const std::string& header) const
  {
    std::ofstream stream;
    if (folder_.empty())
      return stream;
    stream.open(folder_ + "/" + name + ".csv");
    stream.precision(9);
    stream << header << "\n";
    return stream;
  }

private:
  std::string folder_;
};

/// True when `flag` is one of the arguments; removes it.
inline bool takeFlag(int& argc, char** argv, const std::string& flag)
{
  for (int i = 1; i < argc; ++i)
  {
    if (flag != argv[i])
      continue;
    for (int j = i; j + 1 < argc; ++j)
      argv[j] = argv[j + 1];
    --argc;
    return true;
  }
  return false;
}
}  // namespace diff_drive_nav
