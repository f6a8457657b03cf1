/// \file
/// Loading occupancy maps from files, ROS-free: map_server's YAML + image format (with its exact
/// semantics) and the Moving AI Lab `.map` grid benchmark format.
#pragma once

#include <cstddef>
#include <string>

#include "diff_drive_nav/core/occupancy_grid.h"
#include "diff_drive_nav/core/types.h"

namespace diff_drive_nav
{
/// Most cells a map file may hold: 10^8, a 10000 x 10000 map (100 MB of cells, and as much
/// again for the decoded image while it is read). A larger map is refused from its header,
/// before its cells are read or decoded.
constexpr std::size_t kMaxMapCells = 100000000;
/// Widest and tallest map image [pixels]: SDL_image 1.2, map_server's image library, keeps a
/// row's length in 16 bits and refuses wider or taller images ("Out of memory").
constexpr int kMaxMapImageWidth = 16383;
constexpr int kMaxMapImageHeight = 65535;

/// How map_server turns a pixel into a cell value.
enum class MapMode
{
  kTrinary,  ///< 0 free, 100 occupied, -1 unknown
  kScale,    ///< 0 free, 100 occupied, 1..99 in between (-1 for transparent pixels)
  kRaw,      ///< The pixel value itself, stored as int8 as map_server does
};

/// What a map_server YAML says (the keys of map_server, with its defaults for the optional ones).
struct MapMetadataFile
{
  std::string image;              ///< Image path, relative to the YAML's folder unless absolute
  double resolution = 0.0;        ///< Cell edge length [m/cell], > 0
  Pose2D origin;                  ///< Pose of the image's lower-left pixel corner [m, m, rad]
  bool negate = false;            ///< true: white is occupied, black is free
  double occupied_thresh = 0.65;  ///< Occupancy above this is occupied, in [0, 1]
  double free_thresh = 0.196;     ///< Occupancy below this is free, in [0, occupied_thresh)
  MapMode mode = MapMode::kTrinary;

  /// Throws std::invalid_argument naming the field that breaks its rule.
  void validate() const;
};

/// Reads and validates a map_server YAML; the image path comes back resolved against the YAML's
/// folder. Required keys as in map_server: image, resolution, origin, negate, occupied_thresh,
/// free_thresh; mode is optional (trinary).
/// \throws std::invalid_argument naming the file and the field (also when the file is no
///         regular file)
MapMetadataFile loadMapMetadataFile(const std::string& yaml_path);

/// Turns an image into a grid with map_server's rules: pixel mean over the colour channels (the
/// alpha channel too in trinary mode, as map_server does), inverted when negate, occupancy
/// (255 - p) / 255, occupied above occupied_thresh, free below free_thresh, unknown in between
/// (trinary) or scaled to 1..99 (scale); image row 0 becomes the grid's top row.
/// The image is decoded by SDL_image (PGM, PNG, BMP, ...), the library map_server uses. The
/// size of a PNM, PNG or BMP image is checked from its header before it is decoded (other
/// formats after): at most kMaxMapImageWidth x kMaxMapImageHeight pixels and kMaxMapCells.
/// \throws std::invalid_argument naming the image when it cannot be read, is no regular file
///         (a FIFO or a device would block the reader for good) or is larger than the limits
OccupancyGrid loadMapImage(const MapMetadataFile& metadata);

/// loadMapImage(loadMapMetadataFile(yaml_path)); errors name the YAML file.
OccupancyGrid loadMapYaml(const std::string& yaml_path);

/// Loads a Moving AI `.map` file (header `type`, `height H`, `width W`, `map`, then H rows of W
/// characters; `.`, `G`, `S` free, `@`, `O`, `T`, `W` blocked; LF or CRLF line ends; at most
/// kMaxMapCells cells, checked from the header). File row 0
/// is the top, so it becomes grid row H - 1; cell (x, y) of the file is grid cell
/// (x, H - 1 - y).
/// \param path        File path
/// \param resolution  Edge length given to one character [m/cell], > 0
/// \param origin      Pose of the grid's lower-left corner [m, m, rad]
/// \throws std::invalid_argument naming the file, the line and the problem (also when the file
///         is no regular file)
OccupancyGrid loadMovingAiMap(const std::string& path, double resolution = 1.0,
                              const Pose2D& origin = Pose2D{});

/// What a loaded map cannot be used for, for the log: empty when some cell is free (known and
/// below occupied_threshold), else a sentence naming the problem (every cell unknown, or no
/// free cell) and its consequence (no start or goal can be planned on it).
/// \param occupied_threshold  Cells >= this are obstacles (the nodes' occupied_threshold)
std::string mapContentProblem(const OccupancyGrid& grid, int occupied_threshold = 65);

/// True when the path ends in `.map` (a Moving AI grid) rather than a map_server YAML.
bool isMovingAiMapPath(const std::string& path);

/// Loads either format by the file name: `.map` -> loadMovingAiMap (resolution 1 m, origin 0),
/// anything else -> loadMapYaml.
OccupancyGrid loadAnyMap(const std::string& path);

}  // namespace diff_drive_nav

namespace diff_drive_nav
{
/// Parameters of the map_publisher node (config/map_publisher.yaml).
struct MapPublisherParams
{
  std::string map_file;          ///< ~map_file: a map_server YAML, or a Moving AI `.map`; required
  std::string frame_id = "map";  ///< ~frame_id: frame of the published grid

  /// Throws std::invalid_argument naming the parameter that breaks its rule.
  void validate() const;
};

}  // namespace diff_drive_nav
