// The map loader against map_server's rules, on small maps the test writes itself, plus the
// package's default map and the third-party benchmark maps.
#include <gtest/gtest.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "diff_drive_nav/io/map_loader.h"
#include "diff_drive_nav/io/png_writer.h"
#include "expect_rejected.h"

namespace diff_drive_nav
{
namespace
{
constexpr double kExact = 1e-12;

/// A fresh folder for the files of one test.
std::string makeTempFolder()
{
  std::string pattern = testing::TempDir() + "/test_maps_XXXXXX";
  const char* folder = mkdtemp(&pattern[0]);
  return folder ? folder : testing::TempDir();
}

void writeFile(const std::string& path, const std::string& content)
{
  std::ofstream(path, std::ios::binary) << content;
}

/// A binary 8-bit PGM, rows top to bottom.
void writePgm(const std::string& path, int width, int height, const std::vector<int>& pixels)
{
  std::string content = "P5\n" + std::to_string(width) + " " + std::to_string(height) + "\n255\n";
  for (int p : pixels)
    content.push_back(static_cast<char>(p));
  writeFile(path, content);
}

std::string yamlText(const std::string& image, const std::string& extra = "",
                     const std::string& thresholds = "occupied_thresh: 0.65\nfree_thresh: 0.196\n")
{
  return "image: " + image + "\nresolution: 0.1\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n" +
         thresholds + extra;
}

class MapLoaderTest : public testing::Test
{
protected:
  void SetUp() override
  {
    folder_ = makeTempFolder();
    // Image rows top to bottom: black, map_server free (254), unknown grey (205) / three greys
    // inside the thresholds / white.
    writePgm(folder_ + "/small.pgm", 3, 2, {0, 254, 205, 100, 140, 255});
  }

  /// Loads small.pgm through a YAML with the given extra lines.
  OccupancyGrid load(const std::string& extra,
                     const std::string& thresholds = "occupied_thresh: 0.65\nfree_thresh: 0.196\n")
  {
    const std::string yaml = folder_ + "/small.yaml";
    writeFile(yaml, yamlText("small.pgm", extra, thresholds));
    return loadMapYaml(yaml);
  }

  std::string folder_;
};

// Image row 0 is the top of the map: grid row height - 1.
int at(const OccupancyGrid& grid, int image_col, int image_row)
{
  return grid.at({image_col, grid.height() - 1 - image_row});
}

TEST_F(MapLoaderTest, TrinaryModeThresholdsTheOccupancy)
{
  const OccupancyGrid grid = load("mode: trinary\n");
  ASSERT_EQ(grid.width(), 3);
  ASSERT_EQ(grid.height(), 2);
  EXPECT_EQ(at(grid, 0, 0), kOccupiedCell);  // occupancy 1.0
  EXPECT_EQ(at(grid, 1, 0), kFreeCell);      // 1 / 255 < free_thresh
  EXPECT_EQ(at(grid, 2, 0), kUnknownCell);   // 50 / 255 = 0.19608 > free_thresh = 0.196
  EXPECT_EQ(at(grid, 0, 1), kUnknownCell);   // 155 / 255 = 0.608 < occupied_thresh
  EXPECT_EQ(at(grid, 1, 1), kUnknownCell);
  EXPECT_EQ(at(grid, 2, 1), kFreeCell);
}

TEST_F(MapLoaderTest, ModeDefaultsToTrinary)
{
  const OccupancyGrid grid = load("");
  EXPECT_EQ(at(grid, 1, 1), kUnknownCell);
}

TEST_F(MapLoaderTest, NegateSwapsBlackAndWhite)
{
  const std::string yaml = folder_ + "/negated.yaml";
  std::string text = yamlText("small.pgm");
  text.replace(text.find("negate: 0"), 9, "negate: 1");
  writeFile(yaml, text);
  const OccupancyGrid negated = loadMapYaml(yaml);
  EXPECT_EQ(at(negated, 0, 0), kFreeCell);      // black is free
  EXPECT_EQ(at(negated, 2, 1), kOccupiedCell);  // white is occupied
  EXPECT_EQ(at(negated, 1, 0), kOccupiedCell);  // 254 -> occupancy 254 / 255
}

TEST_F(MapLoaderTest, ScaleModeMapsTheUnknownBandTo1To99)
{
  // Pixel 140: occupancy 115 / 255 = 0.45098; (0.45098 - 0.2) / (0.6 - 0.2) = 0.62745;
  // 1 + 98 * 0.62745 = 62.49 -> 62 (map_server truncates).
  const OccupancyGrid grid = load("mode: scale\n", "occupied_thresh: 0.6\nfree_thresh: 0.2\n");
  EXPECT_EQ(at(grid, 1, 1), 62);
  EXPECT_EQ(at(grid, 0, 0), kOccupiedCell);
  EXPECT_EQ(at(grid, 2, 1), kFreeCell);
}

TEST_F(MapLoaderTest, RawModeStoresThePixelAsInt8)
{
  const OccupancyGrid grid = load("mode: raw\n");
  EXPECT_EQ(at(grid, 0, 0), 0);
  EXPECT_EQ(at(grid, 0, 1), 100);
  EXPECT_EQ(at(grid, 1, 1), static_cast<std::int8_t>(140));
  EXPECT_EQ(at(grid, 2, 1), static_cast<std::int8_t>(255));  // -1, as map_server gives
}

TEST_F(MapLoaderTest, OriginWithYawAndResolution)
{
  const std::string yaml = folder_ + "/rotated.yaml";
  writeFile(yaml,
            "image: small.pgm\nresolution: 0.25\norigin: [1.5, -2.0, 1.5707963267948966]\n"
            "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  const OccupancyGrid grid = loadMapYaml(yaml);
  EXPECT_NEAR(grid.resolution(), 0.25, kExact);
  EXPECT_NEAR(grid.origin().x, 1.5, kExact);
  EXPECT_NEAR(grid.origin().y, -2.0, kExact);
  EXPECT_NEAR(grid.origin().theta, M_PI / 2.0, kExact);
  // The lower-left pixel (image row 1, col 0) is cell (0, 0), at the origin rotated by 90 deg.
  double x = 0.0, y = 0.0;
  grid.cellCenter({0, 0}, x, y);
  EXPECT_NEAR(x, 1.5 - 0.125, kExact);
  EXPECT_NEAR(y, -2.0 + 0.125, kExact);
}

TEST_F(MapLoaderTest, AbsoluteImagePath)
{
  const std::string yaml = folder_ + "/sub_absolute.yaml";
  writeFile(yaml, yamlText(folder_ + "/small.pgm"));
  EXPECT_EQ(loadMapYaml(yaml).width(), 3);
}

TEST_F(MapLoaderTest, ColourPngAveragesTheChannels)
{
  RgbImage image(2, 1);
  image.set(0, 0, 255, 0, 0);    // mean 85: occupancy 0.667 > 0.65
  image.set(1, 0, 0, 255, 255);  // mean 170: occupancy 0.333, unknown
  writePng(folder_ + "/colour.png", image);
  const std::string yaml = folder_ + "/colour.yaml";
  writeFile(yaml, yamlText("colour.png"));
  const OccupancyGrid grid = loadMapYaml(yaml);
  ASSERT_EQ(grid.width(), 2);
  EXPECT_EQ(grid.at({0, 0}), kOccupiedCell);
  EXPECT_EQ(grid.at({1, 0}), kUnknownCell);
}

/// The message of the std::invalid_argument that loading throws ("" when it does not throw).
std::string loadError(const std::string& yaml)
{
  return invalidArgumentMessage([&yaml] { loadMapYaml(yaml); });
}

TEST_F(MapLoaderTest, ErrorsNameTheFileAndTheField)
{
  const std::string yaml = folder_ + "/bad.yaml";
  const std::string good = yamlText("small.pgm");
  struct Case
  {
    std::string text;
    std::string field;
  };
  auto without = [&](const std::string& key)
  {
    std::string text = good;
    const std::size_t begin = text.find(key + ":");
    text.erase(begin, text.find('\n', begin) + 1 - begin);
    return text;
  };
  const std::vector<Case> cases = {
      {without("image"), "image"},
      {without("resolution"), "resolution"},
      {without("origin"), "origin"},
      {without("negate"), "negate"},
      {without("occupied_thresh"), "occupied_thresh"},
      {without("free_thresh"), "free_thresh"},
      {yamlText("small.pgm", "mode: fancy\n"), "mode"},
      {yamlText("missing.pgm"), "missing.pgm"},
      {yamlText("small.pgm", "", "occupied_thresh: 0.3\nfree_thresh: 0.5\n"),
       "free_thresh = 0.5: must be < occupied_thresh = 0.3"},
      {yamlText("small.pgm", "", "occupied_thresh: 0.3\nfree_thresh: -0.1\n"),
       "free_thresh = -0.1: must be >= 0"},
      {yamlText("small.pgm", "", "occupied_thresh: 1.5\nfree_thresh: 0.5\n"), "occupied_thresh"},
      {"image: small.pgm\nresolution: 0\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\n"
       "free_thresh: 0.196\n",
       "resolution"},
      {"image: small.pgm\nresolution: 0.1\norigin: [0, 0]\nnegate: 0\noccupied_thresh: 0.65\n"
       "free_thresh: 0.196\n",
       "origin"},
      {"image: [unclosed\n", "YAML"},
  };
  for (const Case& c : cases)
  {
    writeFile(yaml, c.text);
    const std::string message = loadError(yaml);
    EXPECT_NE(message.find(yaml), std::string::npos) << c.field << ": " << message;
    EXPECT_NE(message.find(c.field), std::string::npos) << c.field << ": " << message;
  }
  EXPECT_NE(loadError(folder_ + "/nonexistent.yaml").find("nonexistent.yaml"), std::string::npos);
}

TEST_F(MapLoaderTest, AnImageThatIsNoImageIsAnError)
{
  writeFile(folder_ + "/garbage.pgm", "this is not an image");
  const std::string yaml = folder_ + "/garbage.yaml";
  writeFile(yaml, yamlText("garbage.pgm"));
  EXPECT_NE(loadError(yaml).find("garbage.pgm"), std::string::npos);
}

TEST_F(MapLoaderTest, MovingAiMapRowsAreFlippedAndCrlfIsAccepted)
{
  const std::string path = folder_ + "/small.map";
  writeFile(path, "type octile\r\nheight 2\r\nwidth 3\r\nmap\r\n.@T\r\nGSW\r\n");
  const OccupancyGrid grid = loadMovingAiMap(path, 0.5);
  ASSERT_EQ(grid.width(), 3);
  ASSERT_EQ(grid.height(), 2);
  EXPECT_NEAR(grid.resolution(), 0.5, kExact);
  // File row 0 is the top: grid row 1.
  EXPECT_EQ(grid.at({0, 1}), kFreeCell);
  EXPECT_EQ(grid.at({1, 1}), kOccupiedCell);
  EXPECT_EQ(grid.at({2, 1}), kOccupiedCell);
  EXPECT_EQ(grid.at({0, 0}), kFreeCell);
  EXPECT_EQ(grid.at({1, 0}), kFreeCell);
  EXPECT_EQ(grid.at({2, 0}), kOccupiedCell);
}

TEST_F(MapLoaderTest, MovingAiErrorsNameTheProblem)
{
  const std::string path = folder_ + "/bad.map";
  auto error = [&](const std::string& text)
  {
    writeFile(path, text);
    return invalidArgumentMessage([&path] { loadMovingAiMap(path); });
  };
  EXPECT_NE(error("type octile\nheight 1\nwidth 2\nmap\n.x\n").find("unknown symbol 'x'"),
            std::string::npos);
  EXPECT_NE(error("type octile\nheight 2\nwidth 2\nmap\n..\n").find("map row 1"),
            std::string::npos);
  EXPECT_NE(error("type octile\nheight 1\nwidth 3\nmap\n..\n").find("width 3"), std::string::npos);
  EXPECT_NE(error("type octile\nwidth 2\n").find("height"), std::string::npos);
}

TEST(MapPublisherParams, RequiresAMapFile)
{
  MapPublisherParams params;
  EXPECT_THROW(params.validate(), std::invalid_argument);
  params.map_file = "map.yaml";
  EXPECT_NO_THROW(params.validate());
  params.frame_id = "";
  EXPECT_THROW(params.validate(), std::invalid_argument);
}

TEST(DefaultMap, IsTenByEightMetresAtFiveCentimetres)
{
  const OccupancyGrid grid = loadMapYaml(std::string(PACKAGE_SOURCE_DIR) + "/maps/default.yaml");
  EXPECT_EQ(grid.width(), 200);
  EXPECT_EQ(grid.height(), 160);
  EXPECT_NEAR(grid.resolution(), 0.05, kExact);
  CellIndex start;
  ASSERT_TRUE(grid.worldToCell(1.0, 1.0, start));
  EXPECT_EQ(grid.at(start), kFreeCell);
}

TEST(BenchmarkMaps, TurtlebotWorldLoadsAsMapServerDoes)
{
  const OccupancyGrid grid =
      loadMapYaml(std::string(BENCHMARK_DIR) + "/mapserver/turtlebot3_world/map.yaml");
  EXPECT_EQ(grid.width(), 384);
  EXPECT_EQ(grid.height(), 384);
  EXPECT_NEAR(grid.origin().x, -10.0, kExact);
  int free = 0, occupied = 0, unknown = 0;
  for (std::int8_t value : grid.data())
  {
    free += value == kFreeCell;
    occupied += value == kOccupiedCell;
    unknown += value == kUnknownCell;
  }
  // Trinary output only, and all three kinds present in a SLAM map.
  EXPECT_EQ(free + occupied + unknown, 384 * 384);
  EXPECT_GT(free, 0);
  EXPECT_GT(occupied, 0);
  EXPECT_GT(unknown, 0);
}

TEST(BenchmarkMaps, MovingAiArenaLoads)
{
  const OccupancyGrid grid = loadAnyMap(std::string(BENCHMARK_DIR) + "/movingai/AR0500SR.map");
  EXPECT_EQ(grid.width(), 320);
  EXPECT_EQ(grid.height(), 320);
}

// ---------------------------------------------------------------------------------------------
// Map files at the limits: files that are no regular file, sizes beyond the stated
// limits (refused from the header, before any cell is decoded), inputs the fuzzer found, and
// maps that load but hold no free cell.

/// Fails the test (the process dies of SIGALRM) when the body blocks: a loader waiting on a FIFO
/// would otherwise hang the whole test run.
template <typename Body>
void withinSeconds(unsigned seconds, Body body)
{
  alarm(seconds);
  body();
  alarm(0);
}

TEST_F(MapLoaderTest, AFifoIsRefusedInsteadOfBlockingTheLoader)
{
  const std::string fifo = folder_ + "/fifo.pgm";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  const std::string yaml = folder_ + "/fifo.yaml";
  writeFile(yaml, yamlText("fifo.pgm"));
  withinSeconds(10,
                [&]
                {
                  expectInvalidArgumentNaming([&] { loadMapYaml(yaml); },
                                              fifo + ": is a FIFO, not a regular file");
                  expectInvalidArgumentNaming([&] { loadMapYaml(fifo); }, "is a FIFO");
                  expectInvalidArgumentNaming([&] { loadMovingAiMap(fifo); }, "is a FIFO");
                });
}

TEST_F(MapLoaderTest, AFolderOrADeviceIsNoImage)
{
  const std::string yaml = folder_ + "/folder.yaml";
  writeFile(yaml, yamlText(folder_));
  expectInvalidArgumentNaming([&] { loadMapYaml(yaml); }, "is a folder, not a regular file");
  writeFile(yaml, yamlText("/dev/zero"));
  withinSeconds(10,
                [&] {
                  expectInvalidArgumentNaming([&] { loadMapYaml(yaml); },
                                              "/dev/zero: is a character device");
                });
}

/// The limits as the messages state them.
const std::string kLimitText = "at most 100000000 cells";

TEST_F(MapLoaderTest, A20000By20000PgmIsRefusedFromItsHeader)
{
  // Only the header: a loader that decoded the image would fail on the missing pixels instead
  // (SDL_image said "Out of memory" for the whole 400 MB file).
  writeFile(folder_ + "/huge.pgm", "P5\n# a comment\n20000 20000\n255\n");
  const std::string yaml = folder_ + "/huge.yaml";
  writeFile(yaml, yamlText("huge.pgm"));
  expectInvalidArgumentNaming([&] { loadMapYaml(yaml); }, "20000 x 20000 pixels: too large");
  expectInvalidArgumentNaming([&] { loadMapYaml(yaml); }, kLimitText);
}

TEST_F(MapLoaderTest, TheCellAndWidthLimitsHoldForPngAndBmpHeadersToo)
{
  const std::string yaml = folder_ + "/huge.yaml";
  // A PNG whose IHDR says 10001 x 10000 (one row of cells over the limit), no image data.
  std::string png("\x89PNG\r\n\x1a\n\0\0\0\x0dIHDR", 16);
  for (std::uint32_t value : {10001u, 10000u})
    for (int shift = 24; shift >= 0; shift -= 8)
      png.push_back(static_cast<char>((value >> shift) & 0xff));
  png += std::string("\x08\x00\x00\x00\x00", 5);
  writeFile(folder_ + "/huge.png", png);
  writeFile(yaml, yamlText("huge.png"));
  expectInvalidArgumentNaming([&] { loadMapYaml(yaml); }, "10001 x 10000 pixels: too large");

  // A BMP 16384 pixels wide: one pixel wider than SDL_image 1.2 decodes.
  std::string bmp = "BM" + std::string(12, '\0');
  for (std::uint32_t value : {40u, 16384u, 2u})
    for (int shift = 0; shift < 32; shift += 8)
      bmp.push_back(static_cast<char>((value >> shift) & 0xff));
  bmp += std::string(28, '\0');
  writeFile(folder_ + "/wide.bmp", bmp);
  writeFile(yaml, yamlText("wide.bmp"));
  expectInvalidArgumentNaming([&] { loadMapYaml(yaml); }, "16384 x 2 pixels: too large");
  expectInvalidArgumentNaming([&] { loadMapYaml(yaml); }, "16383 x 65535 pixels");
}

TEST_F(MapLoaderTest, AnImageAsWideAsTheLimitLoads)
{
  writePgm(folder_ + "/wide.pgm", kMaxMapImageWidth, 1, std::vector<int>(kMaxMapImageWidth, 254));
  const std::string yaml = folder_ + "/wide.yaml";
  writeFile(yaml, yamlText("wide.pgm"));
  const OccupancyGrid grid = loadMapYaml(yaml);
  EXPECT_EQ(grid.width(), kMaxMapImageWidth);
  EXPECT_EQ(grid.height(), 1);
  EXPECT_EQ(grid.at({kMaxMapImageWidth - 1, 0}), kFreeCell);
}

TEST_F(MapLoaderTest, AMovingAiHeaderOverTheCellLimitIsRefusedBeforeAllocating)
{
  // 10^10 cells: the grid used to be allocated (10 GB) before a single row was read.
  const std::string path = folder_ + "/huge.map";
  writeFile(path, "type octile\nheight 100000\nwidth 100000\nmap\n");
  expectInvalidArgumentNaming([&] { loadMovingAiMap(path); },
                              "height 100000 x width 100000 = 10000000000 cells: too large");
  expectInvalidArgumentNaming([&] { loadMovingAiMap(path); }, kLimitText);
}

/// The fuzz seed test/fuzz/map_yaml/<name> (YAML, NUL, image bytes) written as the harness does;
/// returns the YAML's path.
std::string writeFuzzInput(const std::string& folder, const std::string& name)
{
  std::ifstream file(std::string(PACKAGE_SOURCE_DIR) + "/test/fuzz/map_yaml/" + name,
                     std::ios::binary);
  std::ostringstream content;
  content << file.rdbuf();
  const std::string input = content.str();
  const std::size_t nul = input.find('\0');
  EXPECT_NE(nul, std::string::npos) << name;
  writeFile(folder + "/map.yaml", input.substr(0, nul));
  writeFile(folder + "/image", input.substr(nul + 1));
  return folder + "/map.yaml";
}

TEST_F(MapLoaderTest, FuzzFoundBmpOfZeroBitsPerPixelIsRefused)
{
  // fuzz_map_yaml: SDL_image decodes this BMP (bit count 0) into a 2 x 2 surface of 0 bytes per
  // pixel; the pixel loop read the byte before the pixel buffer (heap-buffer-overflow). Now
  // refused from its header, before SDL_image decodes it.
  const std::string yaml = writeFuzzInput(folder_, "crash_bmp_zero_bits_per_pixel");
  expectInvalidArgumentNaming([&] { loadMapYaml(yaml); }, "a BMP of 0 bits per pixel");
}

TEST_F(MapLoaderTest, FuzzFoundBmpOfAnUndefinedBitCountIsRefusedBeforeDecoding)
{
  // fuzz_map_yaml: 512 x 65535 pixels (within the cell limit) of 64128 bits each; SDL_image
  // computed its row size in int arithmetic and asked calloc for 2^64 - 1.6 GB.
  const std::string yaml = writeFuzzInput(folder_, "crash_bmp_64128_bits_per_pixel");
  expectInvalidArgumentNaming([&] { loadMapYaml(yaml); }, "a BMP of 64128 bits per pixel");
  expectInvalidArgumentNaming([&] { loadMapYaml(yaml); }, "1, 4, 8, 16, 24 or 32");
}

TEST_F(MapLoaderTest, ABmpHeaderCutOffBeforeItsBitCountIsRefused)
{
  // 2 x 2 pixels, the Windows header's size fields and nothing after them.
  std::string bmp = "BM" + std::string(12, '\0');
  for (std::uint32_t value : {40u, 2u, 2u})
    for (int shift = 0; shift < 32; shift += 8)
      bmp.push_back(static_cast<char>((value >> shift) & 0xff));
  writeFile(folder_ + "/short.bmp", bmp);
  const std::string yaml = folder_ + "/short.yaml";
  writeFile(yaml, yamlText("short.bmp"));
  expectInvalidArgumentNaming([&] { loadMapYaml(yaml); },
                              "the BMP header is cut off after 26 bytes");
}

TEST_F(MapLoaderTest, FuzzFoundPngChunkLongerThanTheFileIsRefused)
{
  // fuzz_map_yaml (timeout): after IHDR a chunk claims 1768252511 bytes of a 195-byte file;
  // SDL_image ignores the short reads and libpng checksummed that much nothing (seconds).
  const std::string yaml = writeFuzzInput(folder_, "timeout_png_chunk_longer_than_file");
  expectInvalidArgumentNaming([&] { loadMapYaml(yaml); },
                              "PNG chunk at byte 33 claims 1768252511 bytes of data");
  expectInvalidArgumentNaming([&] { loadMapYaml(yaml); }, "truncated or corrupt");
}

TEST_F(MapLoaderTest, AOneByOneMapLoads)
{
  writePgm(folder_ + "/one.pgm", 1, 1, {0});
  const std::string yaml = folder_ + "/one.yaml";
  writeFile(yaml, yamlText("one.pgm"));
  const OccupancyGrid grid = loadMapYaml(yaml);
  EXPECT_EQ(grid.width(), 1);
  EXPECT_EQ(grid.height(), 1);
  EXPECT_EQ(grid.at({0, 0}), kOccupiedCell);
  EXPECT_NE(mapContentProblem(grid).find("the 1 x 1 map has no free cell (1 occupied, 0 unknown)"),
            std::string::npos);
  writePgm(folder_ + "/one.pgm", 1, 1, {254});
  EXPECT_EQ(mapContentProblem(loadMapYaml(yaml)), "");
}

TEST_F(MapLoaderTest, MapsWithoutFreeCellsLoadAndSayWhy)
{
  writePgm(folder_ + "/unknown.pgm", 3, 2, std::vector<int>(6, 205));
  const std::string yaml = folder_ + "/unknown.yaml";
  writeFile(yaml, yamlText("unknown.pgm"));
  const OccupancyGrid unknown = loadMapYaml(yaml);
  EXPECT_EQ(mapContentProblem(unknown),
            "every cell of the 3 x 2 map is unknown: no start or goal can be planned on it");

  writePgm(folder_ + "/unknown.pgm", 3, 2, {0, 0, 205, 0, 205, 0});
  EXPECT_EQ(mapContentProblem(loadMapYaml(yaml)),
            "the 3 x 2 map has no free cell (4 occupied, 2 unknown): no start or goal can be "
            "planned on it");

  // Scale mode: cells below occupied_threshold count as free, those at or above it do not.
  OccupancyGrid scaled(2, 1, 0.1, Pose2D{}, 70);
  EXPECT_NE(mapContentProblem(scaled), "");
  EXPECT_EQ(mapContentProblem(scaled, 80), "");
}

}  // namespace
}  // namespace diff_drive_nav
