#include "diff_drive_nav/io/map_loader.h"

#include <SDL_image.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "diff_drive_nav/core/robot_params.h"

namespace diff_drive_nav
{
namespace
{
[[noreturn]] void throwMapError(const std::string& file, const std::string& problem)
{
  throw std::invalid_argument(file + ": " + problem);
}

/// node[key] converted to T; a missing or ill-typed key is an error naming it.
template <typename T>
T requireKey(const YAML::Node& root, const std::string& file, const std::string& key)
{
  if (!root[key])
    throwMapError(file, "missing key '" + key + "'");
  try
  {
    return root[key].as<T>();
  }
  catch (const YAML::Exception&)
  {
    throwMapError(file, "key '" + key + "' has an invalid value");
  }
}

MapMode parseMode(const std::string& file, const std::string& text)
{
  if (text == "trinary")
    return MapMode::kTrinary;
  if (text == "scale")
    return MapMode::kScale;
  if (text == "raw")
    return MapMode::kRaw;
  throwMapError(file, "mode '" + text + "' is not one of trinary, scale, raw");
}

std::string folderOf(const std::string& path)
{
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string(".") : path.substr(0, slash);
}

struct SurfaceDeleter
{
  void operator()(SDL_Surface* surface) const { SDL_FreeSurface(surface); }
};

/// The cell value map_server's image_loader.cpp gives a pixel of mean colour color_avg.
std::int8_t cellValue(const MapMetadataFile& metadata, double color_avg, int alpha)
{
  if (metadata.negate)
    color_avg = 255.0 - color_avg;
  if (metadata.mode == MapMode::kRaw)
    // map_server stores the (truncated) byte in the int8 data field, values > 127 wrap.
    return static_cast<std::int8_t>(static_cast<unsigned char>(color_avg));
  const double occupancy = (255.0 - color_avg) / 255.0;
  if (occupancy > metadata.occupied_thresh)
    return kOccupiedCell;
  if (occupancy < metadata.free_thresh)
    return kFreeCell;
  if (metadata.mode == MapMode::kTrinary || alpha < 1)
    return kUnknownCell;
  const double ratio =
      (occupancy - metadata.free_thresh) / (metadata.occupied_thresh - metadata.free_thresh);
  return static_cast<std::int8_t>(1.0 + 98.0 * ratio);
}
}  // namespace

void MapMetadataFile::validate() const
{
  if (image.empty())
    throw std::invalid_argument("image: must name an image file");
  requirePositive("resolution", resolution);
  if (!std::isfinite(origin.x) || !std::isfinite(origin.y) || !std::isfinite(origin.theta))
    throw std::invalid_argument("origin: must be three finite numbers [x, y, yaw]");
  if (!(occupied_thresh >= 0.0 && occupied_thresh <= 1.0))
    throw std::invalid_argument("occupied_thresh = " + std::to_string(occupied_thresh) +
                                ": must be in [0, 1]");
  if (!(free_thresh >= 0.0 && free_thresh < occupied_thresh))
    throw std::invalid_argument(
        "free_thresh = " + std::to_string(free_thresh) +
        ": must be in [0, occupied_thresh = " + std::to_string(occupied_thresh) + ")");
}

MapMetadataFile loadMapMetadataFile(const std::string& yaml_path)
{
  YAML::Node root;
  try
  {
    root = YAML::LoadFile(yaml_path);
  }
  catch (const YAML::BadFile&)
  {
    throwMapError(yaml_path, "cannot open the map file");
  }
  catch (const YAML::Exception& error)
  {
    throwMapError(yaml_path, std::string("not valid YAML: ") + error.what());
  }
  if (!root.IsMap())
    throwMapError(yaml_path, "expected a mapping with the keys of a map_server map");

  MapMetadataFile metadata;
  metadata.image = requireKey<std::string>(root, yaml_path, "image");
  metadata.resolution = requireKey<double>(root, yaml_path, "resolution");
  const auto origin = requireKey<std::vector<double>>(root, yaml_path, "origin");
  if (origin.size() != 3)
    throwMapError(yaml_path, "key 'origin' must be a list of 3 numbers [x, y, yaw]");
  metadata.origin = {origin[0], origin[1], origin[2]};
  // map_server reads negate as an integer; accept true/false as well.
  try
  {
    metadata.negate = requireKey<int>(root, yaml_path, "negate") != 0;
  }
  catch (const std::invalid_argument&)
  {
    metadata.negate = requireKey<bool>(root, yaml_path, "negate");
  }
  metadata.occupied_thresh = requireKey<double>(root, yaml_path, "occupied_thresh");
  metadata.free_thresh = requireKey<double>(root, yaml_path, "free_thresh");
  if (root["mode"])
    metadata.mode = parseMode(yaml_path, requireKey<std::string>(root, yaml_path, "mode"));
  try
  {
    metadata.validate();
  }
  catch (const std::invalid_argument& error)
  {
    throwMapError(yaml_path, error.what());
  }
  if (metadata.image.front() != '/')
    metadata.image = folderOf(yaml_path) + "/" + metadata.image;
  return metadata;
}

OccupancyGrid loadMapImage(const MapMetadataFile& metadata)
{
  metadata.validate();
  const std::unique_ptr<SDL_Surface, SurfaceDeleter> image(IMG_Load(metadata.image.c_str()));
  if (!image)
    throwMapError(metadata.image, std::string("cannot read the image: ") + IMG_GetError());

  const int width = image->w;
  const int height = image->h;
  const int row_stride = image->pitch;
  const int channels = image->format->BytesPerPixel;
  // As map_server: trinary mode (and images without alpha) average every channel.
  const int averaged_channels =
      (metadata.mode == MapMode::kTrinary || !image->format->Amask) ? channels : channels - 1;

  OccupancyGrid grid(width, height, metadata.resolution, metadata.origin, kUnknownCell);
  const auto* pixels = static_cast<const unsigned char*>(image->pixels);
  for (int image_row = 0; image_row < height; ++image_row)
  {
    for (int col = 0; col < width; ++col)
    {
      const unsigned char* pixel = pixels + image_row * row_stride + col * channels;
      int color_sum = 0;
      for (int k = 0; k < averaged_channels; ++k)
        color_sum += pixel[k];
      const double color_avg = color_sum / static_cast<double>(averaged_channels);
      const int alpha = channels == 1 ? 1 : pixel[channels - 1];
      // Image row 0 is the top of the map; grid row 0 is the bottom.
      grid.set({col, height - 1 - image_row}, cellValue(metadata, color_avg, alpha));
    }
  }
  return grid;
}

OccupancyGrid loadMapYaml(const std::string& yaml_path)
{
  const MapMetadataFile metadata = loadMapMetadataFile(yaml_path);
  try
  {
    return loadMapImage(metadata);
  }
  catch (const std::invalid_argument& error)
  {
    throwMapError(yaml_path, error.what());
  }
}

namespace
{
/// Reads one "<key> <integer>" header line of a Moving AI map.
int readHeaderNumber(std::istream& in, const std::string& path, const std::string& key)
{
  std::string word;
  long value = 0;
  if (!(in >> word >> value) || word != key || value <= 0 || value > 100000)
    throwMapError(path, "expected the header line '" + key + " <positive integer>'");
  return static_cast<int>(value);
}

std::int8_t movingAiCell(char symbol, bool& known)
{
  known = true;
  switch (symbol)
  {
    case '.':
    case 'G':
    case 'S':
      return kFreeCell;
    case '@':
    case 'O':
    case 'T':
    case 'W':
      return kOccupiedCell;
    default:
      known = false;
      return kUnknownCell;
  }
}
}  // namespace

OccupancyGrid loadMovingAiMap(const std::string& path, double resolution, const Pose2D& origin)
{
  requirePositive("resolution", resolution);
  std::ifstream in(path);
  if (!in)
    throwMapError(path, "cannot open the map file");
  std::string word;
  if (!(in >> word >> word) || word != "octile")
    throwMapError(path, "expected the header line 'type octile'");
  const int height = readHeaderNumber(in, path, "height");
  const int width = readHeaderNumber(in, path, "width");
  if (!(in >> word) || word != "map")
    throwMapError(path, "expected the header line 'map'");
  std::getline(in, word);  // the rest of the "map" line

  OccupancyGrid grid(width, height, resolution, origin, kUnknownCell);
  std::string line;
  for (int file_row = 0; file_row < height; ++file_row)
  {
    const std::string where = "map row " + std::to_string(file_row);
    if (!std::getline(in, line))
      throwMapError(path, where + ": missing, the header says height " + std::to_string(height));
    if (!line.empty() && line.back() == '\r')
      line.pop_back();
    if (static_cast<int>(line.size()) != width)
      throwMapError(path, where + ": " + std::to_string(line.size()) +
                              " characters, the header says width " + std::to_string(width));
    for (int col = 0; col < width; ++col)
    {
      bool known = false;
      const std::int8_t value = movingAiCell(line[col], known);
      if (!known)
        throwMapError(path, where + ", column " + std::to_string(col) + ": unknown symbol '" +
                                std::string(1, line[col]) + "'");
      grid.set({col, height - 1 - file_row}, value);
    }
  }
  return grid;
}

bool isMovingAiMapPath(const std::string& path)
{
  const std::string suffix = ".map";
  return path.size() > suffix.size() &&
         path.compare(path.size() - suffix.size(), suffix.size(), suffix) == 0;
}

OccupancyGrid loadAnyMap(const std::string& path)
{
  return isMovingAiMapPath(path) ? loadMovingAiMap(path) : loadMapYaml(path);
}

void MapPublisherParams::validate() const
{
  if (map_file.empty())
    throw std::invalid_argument("map_file: must be set to a map_server YAML (or a .map file)");
  if (frame_id.empty())
    throw std::invalid_argument("frame_id: must not be empty");
}

}  // namespace diff_drive_nav
