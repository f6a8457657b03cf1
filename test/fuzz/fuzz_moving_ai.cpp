// Fuzz harness: the Moving AI `.map` parser (loadMovingAiMap). Input: the file's bytes.
// Any outcome but a grid or std::invalid_argument is a finding, and so is a grid whose size or
// cells break the format (only free and occupied cells, width x height within the limit).
#include <cstdint>
#include <cstdlib>
#include <stdexcept>

#include "diff_drive_nav/io/map_loader.h"
#include "fuzz_files.h"

using namespace diff_drive_nav;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  const std::string path = fuzz::writeScratchFile("grid.map", data, size);
  try
  {
    const OccupancyGrid grid = loadMovingAiMap(path, 0.5, Pose2D{1.0, -2.0, 0.3});
    const std::size_t cells =
        static_cast<std::size_t>(grid.width()) * static_cast<std::size_t>(grid.height());
    if (grid.width() <= 0 || grid.height() <= 0 || cells > kMaxMapCells ||
        grid.data().size() != cells)
      std::abort();
    for (const std::int8_t cell : grid.data())
      if (cell != kFreeCell && cell != kOccupiedCell)
        std::abort();
  }
  catch (const std::invalid_argument&)
  {
  }
  return 0;
}
