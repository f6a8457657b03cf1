#include "diff_drive_nav/io/map_saver.h"

#include <charconv>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace diff_drive_nav
{
namespace
{
/// The shortest text that reads back as the same value (a float stays a float: the resolution
/// of nav_msgs/MapMetaData is a float32, so 0.05 is written as 0.05, not 0.0500000007).
template <typename T>
std::string shortest(T value)
{
  char buffer[64];
  const std::to_chars_result result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}
}  // namespace

std::string saveMapYaml(const OccupancyGrid& grid, const std::string& base, int occupied_threshold,
                        int free_threshold)
{
  if (base.empty())
    throw std::invalid_argument("save map: the file name is empty");
  if (grid.width() <= 0 || grid.height() <= 0)
    throw std::invalid_argument(base + ": the map is empty (" + std::to_string(grid.width()) +
                                " x " + std::to_string(grid.height()) + " cells), not saved");
  const std::string pgm_path = base + ".pgm";
  const std::string yaml_path = base + ".yaml";
  {
    std::ofstream pgm(pgm_path, std::ios::binary);
    if (!pgm)
      throw std::invalid_argument(pgm_path + ": cannot open the file for writing");
    pgm << "P5\n# diff_drive_nav map, " << grid.resolution() << " m/pix\n"
        << grid.width() << " " << grid.height() << "\n255\n";
    std::vector<char> row(static_cast<std::size_t>(grid.width()));
    for (int image_row = 0; image_row < grid.height(); ++image_row)
    {
      const int grid_row = grid.height() - 1 - image_row;  // the image's top is the last row
      for (int col = 0; col < grid.width(); ++col)
      {
        const int value = grid.at(CellIndex{col, grid_row});
        const int pixel = value >= occupied_threshold               ? kSavedOccupiedPixel
                          : (value >= 0 && value <= free_threshold) ? kSavedFreePixel
                                                                    : kSavedUnknownPixel;
        row[col] = static_cast<char>(pixel);
      }
      pgm.write(row.data(), static_cast<std::streamsize>(row.size()));
    }
    if (!pgm)
      throw std::invalid_argument(pgm_path + ": writing failed");
  }
  // The YAML names the image relative to itself, so the pair can be moved together.
  const std::size_t slash = pgm_path.find_last_of('/');
  const std::string image = slash == std::string::npos ? pgm_path : pgm_path.substr(slash + 1);
  std::ofstream yaml(yaml_path);
  if (!yaml)
    throw std::invalid_argument(yaml_path + ": cannot open the file for writing");
  const double resolution = grid.resolution();
  const bool is_float = static_cast<double>(static_cast<float>(resolution)) == resolution;
  yaml << "image: " << image << "\nresolution: "
       << (is_float ? shortest(static_cast<float>(resolution)) : shortest(resolution))
       << "\norigin: [" << shortest(grid.origin().x) << ", " << shortest(grid.origin().y) << ", "
       << shortest(grid.origin().theta) << "]\nnegate: 0\noccupied_thresh: 0.65\n"
       << "free_thresh: 0.196\nmode: trinary\n";
  if (!yaml)
    throw std::invalid_argument(yaml_path + ": writing failed");
  return yaml_path;
}

}  // namespace diff_drive_nav
