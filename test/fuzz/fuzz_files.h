/// \file
/// Helpers of the fuzz harnesses whose code under test reads files: one private folder per
/// fuzzing process, files rewritten for every input.
#pragma once

#include <stdlib.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

namespace diff_drive_nav
{
namespace fuzz
{
/// A folder of this process's own under the system's temp directory, made on first use.
inline const std::string& scratchFolder()
{
  static const std::string folder = []
  {
    const char* tmp = getenv("TMPDIR");
    std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/diff_drive_nav_fuzz_XXXXXX";
    if (!mkdtemp(&pattern[0]))
    {
      std::perror("mkdtemp");
      abort();
    }
    return pattern;
  }();
  return folder;
}

/// Writes size bytes to folder/name, replacing the file; aborts when that fails (a harness
/// that silently stops writing its input would fuzz nothing).
inline std::string writeScratchFile(const std::string& name, const std::uint8_t* data,
                                    std::size_t size)
{
  const std::string path = scratchFolder() + "/" + name;
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (!file || (size > 0 && std::fwrite(data, 1, size, file) != size) || std::fclose(file) != 0)
  {
    std::perror(path.c_str());
    abort();
  }
  return path;
}

/// Removes folder/name if it is there.
inline void removeScratchFile(const std::string& name)
{
  unlink((scratchFolder() + "/" + name).c_str());
}

}  // namespace fuzz
}  // namespace diff_drive_nav
