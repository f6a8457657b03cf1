#include "diff_drive_nav/io/map_loader.h"

#include <SDL_image.h>
#include <sys/stat.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "diff_drive_nav/core/validation.h"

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

/// Refuses a path that is there but no regular file: reading a FIFO blocks until a writer
/// comes (for good, and SIGINT does not end it), a device may never end, a folder is no map.
/// A path that is not there is left to the reader, whose "cannot open" names it.
void requireRegularFile(const std::string& path)
{
  struct stat status
  {
  };
  if (stat(path.c_str(), &status) != 0 || S_ISREG(status.st_mode))
    return;
  const char* kind = S_ISFIFO(status.st_mode)   ? "a FIFO"
                     : S_ISDIR(status.st_mode)  ? "a folder"
                     : S_ISCHR(status.st_mode)  ? "a character device"
                     : S_ISBLK(status.st_mode)  ? "a block device"
                     : S_ISSOCK(status.st_mode) ? "a socket"
                                                : "not a file";
  throwMapError(path, std::string("is ") + kind + ", not a regular file: refusing to read it");
}

std::string sizeLimitText()
{
  return "a map may have at most " + std::to_string(kMaxMapCells) + " cells (kMaxMapCells), " +
         std::to_string(kMaxMapImageWidth) + " x " + std::to_string(kMaxMapImageHeight) +
         " pixels as an image";
}

/// Refuses an image of width x height pixels larger than the limits.
void requireImageSizeWithinLimits(const std::string& path, long long width, long long height)
{
  if (width > kMaxMapImageWidth || height > kMaxMapImageHeight ||
      width * height > static_cast<long long>(kMaxMapCells))
    throwMapError(path, "the image is " + std::to_string(width) + " x " + std::to_string(height) +
                            " pixels: too large, " + sizeLimitText());
}

std::uint32_t bigEndian32(const unsigned char* p)
{
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) |
         p[3];
}

std::uint32_t littleEndian32(const unsigned char* p)
{
  return (std::uint32_t{p[3]} << 24) | (std::uint32_t{p[2]} << 16) | (std::uint32_t{p[1]} << 8) |
         p[0];
}

/// The next decimal number of a PNM header from at, skipping white space and # comments.
bool pnmNumber(const std::string& header, std::size_t& at, long long& value)
{
  while (at < header.size())
  {
    if (header[at] == '#')
      while (at < header.size() && header[at] != '\n' && header[at] != '\r')
        ++at;
    else if (std::isspace(static_cast<unsigned char>(header[at])))
      ++at;
    else
      break;
  }
  const std::size_t begin = at;
  value = 0;
  while (at < header.size() && std::isdigit(static_cast<unsigned char>(header[at])) &&
         at - begin < 12)
    value = 10 * value + (header[at++] - '0');
  return at > begin;
}

/// The size a PNM (P1..P6), PNG or BMP file's header states, read before SDL_image allocates
/// for it; false for other formats and headers too short to tell (SDL_image then decides).
bool imageSizeFromHeader(const std::string& path, long long& width, long long& height)
{
  std::ifstream file(path, std::ios::binary);
  std::string header(1024, '\0');
  file.read(&header[0], static_cast<std::streamsize>(header.size()));
  header.resize(static_cast<std::size_t>(file.gcount()));
  const auto* bytes = reinterpret_cast<const unsigned char*>(header.data());
  if (header.size() >= 3 && header[0] == 'P' && header[1] >= '1' && header[1] <= '6')
  {
    std::size_t at = 2;
    return pnmNumber(header, at, width) && pnmNumber(header, at, height);
  }
  if (header.size() >= 24 && header.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0 &&
      header.compare(12, 4, "IHDR") == 0)
  {
    width = bigEndian32(bytes + 16);
    height = bigEndian32(bytes + 20);
    return true;
  }
  if (header.size() >= 26 && header.compare(0, 2, "BM") == 0)
  {
    if (littleEndian32(bytes + 14) == 12)  // OS/2 header: 16-bit sizes
    {
      width = bytes[18] | (bytes[19] << 8);
      height = bytes[20] | (bytes[21] << 8);
      return true;
    }
    // Windows headers: signed 32-bit sizes, a negative height for top-down rows.
    width = std::abs(static_cast<long long>(static_cast<std::int32_t>(littleEndian32(bytes + 18))));
    height =
        std::abs(static_cast<long long>(static_cast<std::int32_t>(littleEndian32(bytes + 22))));
    return true;
  }
  return false;
}

/// Refuses a BMP whose bit count is none of those the format defines (1, 4, 8, 16, 24, 32):
/// SDL_image 1.2 sizes the surface's rows from it in int arithmetic, and a header of 512 x 65535
/// pixels at 64128 bits per pixel (found by fuzz_map_yaml) overflowed into an allocation of
/// 2^64 - 1.6 GB. A file that is no BMP is left alone.
void requireBmpBitCountDefined(const std::string& path)
{
  std::ifstream file(path, std::ios::binary);
  unsigned char header[30] = {};
  file.read(reinterpret_cast<char*>(header), sizeof(header));
  const auto length = static_cast<std::size_t>(file.gcount());
  if (length < 18 || header[0] != 'B' || header[1] != 'M')
    return;
  // The OS/2 header (12 bytes) has the bit count at byte 24, the Windows ones at byte 28.
  const std::size_t at = littleEndian32(header + 14) == 12 ? 24 : 28;
  if (length < at + 2)
    throwMapError(path, "the BMP header is cut off after " + std::to_string(length) + " bytes");
  const int bits = header[at] | (header[at + 1] << 8);
  if (bits != 1 && bits != 4 && bits != 8 && bits != 16 && bits != 24 && bits != 32)
    throwMapError(path, "a BMP of " + std::to_string(bits) +
                            " bits per pixel: a BMP has 1, 4, 8, 16, 24 or 32");
}

/// Refuses a PNG whose chunks do not fit in the file. SDL_image ignores a short read, so libpng
/// goes on checksumming the chunk length a corrupt chunk claims (up to 2 GB of nothing): a
/// 195-byte file took seconds (found by fuzz_map_yaml). A file that is no PNG is left alone.
void requirePngChunksWithinFile(const std::string& path)
{
  std::ifstream file(path, std::ios::binary | std::ios::ate);
  const long long size = static_cast<long long>(file.tellg());
  char signature[8] = {};
  file.seekg(0);
  if (!file.read(signature, sizeof(signature)) ||
      std::string(signature, sizeof(signature)) != "\x89PNG\r\n\x1a\n")
    return;
  long long at = sizeof(signature);
  while (at < size)
  {
    unsigned char chunk[8] = {};
    file.seekg(at);
    if (!file.read(reinterpret_cast<char*>(chunk), sizeof(chunk)))
      throwMapError(path, "PNG chunk at byte " + std::to_string(at) + " is cut off");
    const long long length = bigEndian32(chunk);
    const std::string type(reinterpret_cast<const char*>(chunk) + 4, 4);
    // Length, type, data, CRC.
    if (at + 12 + length > size)
      throwMapError(path, "PNG chunk at byte " + std::to_string(at) + " claims " +
                              std::to_string(length) + " bytes of data, the file has " +
                              std::to_string(std::max(0LL, size - at - 12)) +
                              " left: truncated or corrupt");
    if (type == "IEND")
      return;
    at += 12 + length;
  }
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
  requireNonEmpty("image", image, "an image file");
  requirePositive("resolution", resolution);
  requireFinite("origin", origin);
  requireInRange("occupied_thresh", occupied_thresh, 0.0, 1.0);
  requireNonNegative("free_thresh", free_thresh);
  requireBelow("free_thresh", free_thresh, occupied_thresh, "occupied_thresh");
}

MapMetadataFile loadMapMetadataFile(const std::string& yaml_path)
{
  requireRegularFile(yaml_path);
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
  requireRegularFile(metadata.image);
  long long header_width = 0, header_height = 0;
  if (imageSizeFromHeader(metadata.image, header_width, header_height))
    requireImageSizeWithinLimits(metadata.image, header_width, header_height);
  requireBmpBitCountDefined(metadata.image);
  requirePngChunksWithinFile(metadata.image);
  const std::unique_ptr<SDL_Surface, SurfaceDeleter> image(IMG_Load(metadata.image.c_str()));
  if (!image)
    throwMapError(metadata.image, std::string("cannot read the image: ") + IMG_GetError());

  const int width = image->w;
  const int height = image->h;
  const int row_stride = image->pitch;
  const int channels = image->format->BytesPerPixel;
  // Formats the header check does not know are checked once decoded.
  requireImageSizeWithinLimits(metadata.image, width, height);
  // The pixel loop reads BytesPerPixel bytes per pixel, rows pitch apart: a decoder's surface
  // of 0 bytes per pixel (a BMP of bit count 0) or rows shorter than that would be read past.
  if (width <= 0 || height <= 0 || channels < 1 || channels > 4 || row_stride < width * channels ||
      !image->pixels)
    throwMapError(metadata.image, "the decoded image has an unsupported layout (" +
                                      std::to_string(width) + " x " + std::to_string(height) +
                                      " pixels of " + std::to_string(image->format->BitsPerPixel) +
                                      " bits)");
  // As map_server: trinary mode (and images without alpha) average every channel.
  const int averaged_channels =
      (metadata.mode == MapMode::kTrinary || !image->format->Amask) ? channels : channels - 1;

  OccupancyGrid grid(width, height, metadata.resolution, metadata.origin, kUnknownCell);
  const auto* pixels = static_cast<const unsigned char*>(image->pixels);
  for (int image_row = 0; image_row < height; ++image_row)
  {
    for (int col = 0; col < width; ++col)
    {
      const unsigned char* pixel = pixels + static_cast<std::size_t>(image_row) * row_stride +
                                   static_cast<std::size_t>(col) * channels;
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
  requireRegularFile(path);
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
  const long long cells = static_cast<long long>(width) * height;
  if (cells > static_cast<long long>(kMaxMapCells))
    throwMapError(path, "height " + std::to_string(height) + " x width " + std::to_string(width) +
                            " = " + std::to_string(cells) + " cells: too large, " +
                            sizeLimitText());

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

std::string mapContentProblem(const OccupancyGrid& grid, int occupied_threshold)
{
  std::size_t unknown = 0, occupied = 0;
  for (const std::int8_t cell : grid.data())
  {
    if (cell < 0)
      ++unknown;
    else if (cell >= occupied_threshold)
      ++occupied;
    else
      return "";  // a free cell
  }
  const std::string size = std::to_string(grid.width()) + " x " + std::to_string(grid.height());
  const std::string consequence = ": no start or goal can be planned on it";
  if (occupied == 0)
    return "every cell of the " + size + " map is unknown" + consequence;
  return "the " + size + " map has no free cell (" + std::to_string(occupied) + " occupied, " +
         std::to_string(unknown) + " unknown)" + consequence;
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
  requireNonEmpty("map_file", map_file, "a map_server YAML (or a .map file)");
  requireNonEmpty("frame_id", frame_id, "a frame");
}

}  // namespace diff_drive_nav
