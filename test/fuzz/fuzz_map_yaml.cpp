// Fuzz harness: the map_server YAML + image loader (loadMapYaml), the image decoded by SDL_image.
// Input: the YAML text, then a NUL byte, then the bytes of the image file, which the harness
// writes as "image" beside the YAML (the seeds say "image: image"). Without a NUL the whole
// input is the YAML and there is no image file.
// Any outcome but a grid or std::invalid_argument is a finding, and so is a grid that breaks
// the loader's promises (size, the cell limit, cell values of the mode).
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>

#include "diff_drive_nav/io/map_loader.h"
#include "fuzz_files.h"

using namespace diff_drive_nav;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  const auto* nul = static_cast<const std::uint8_t*>(std::memchr(data, 0, size));
  const std::size_t yaml_size = nul ? static_cast<std::size_t>(nul - data) : size;
  const std::string yaml = fuzz::writeScratchFile("map.yaml", data, yaml_size);
  if (nul)
    fuzz::writeScratchFile("image", nul + 1, size - yaml_size - 1);
  else
    fuzz::removeScratchFile("image");

  try
  {
    const OccupancyGrid grid = loadMapYaml(yaml);
    const std::size_t cells =
        static_cast<std::size_t>(grid.width()) * static_cast<std::size_t>(grid.height());
    if (grid.width() <= 0 || grid.height() <= 0 || cells > kMaxMapCells ||
        grid.data().size() != cells)
      std::abort();
    const MapMetadataFile metadata = loadMapMetadataFile(yaml);
    if (metadata.mode != MapMode::kRaw)
      for (const std::int8_t cell : grid.data())
        if (cell < kUnknownCell || cell > kOccupiedCell)
          std::abort();
  }
  catch (const std::invalid_argument&)
  {
  }
  return 0;
}
