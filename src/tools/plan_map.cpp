// plan_map: plans once on a map file without a roscore and draws the result.
//   rosrun diff_drive_nav plan_map MAP START_X START_Y GOAL_X GOAL_Y [options]
// MAP is a map_server YAML or a Moving AI .map (1 m cells, origin 0). Prints the path length,
// the planning time and the roadmap size, and writes a PNG of the map, the inflation, the
// roadmap and the path.
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <map>
#include <stdexcept>
#include <string>

#include "diff_drive_nav/core/supercover_line.h"
#include "diff_drive_nav/io/map_loader.h"
#include "diff_drive_nav/io/png_writer.h"
#include "diff_drive_nav/planning/prm_planner.h"

namespace diff_drive_nav
{
namespace
{
/// The picture is at least this many pixels on its long side (small maps are scaled up).
constexpr int kMinimumImageSize = 800;

struct Options
{
  std::string map_file;
  Pose2D start;
  Pose2D goal;
  InflationParams inflation;
  PrmParams prm;
  std::string output = "plan_map.png";
};

void printUsage()
{
  std::cerr
      << "usage: plan_map MAP START_X START_Y GOAL_X GOAL_Y [--radius R] [--output FILE.png]\n"
         "                [--samples N] [--max-samples M] [--neighbors K] [--connection-radius D]\n"
         "                [--seed S] [--no-simplify] [--allow-unknown]\n"
         "  MAP: a map_server YAML, or a Moving AI .map (1 m cells); positions in metres in\n"
         "  the map frame; R is the robot radius [m] (default 0.2).\n";
}

double parseNumber(const std::string& text, const std::string& what)
{
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(value))
    throw std::invalid_argument(what + ": '" + text + "' is not a number");
  return value;
}

Options parseOptions(int argc, char** argv)
{
  if (argc < 6)
    throw std::invalid_argument("expected MAP START_X START_Y GOAL_X GOAL_Y");
  Options options;
  options.map_file = argv[1];
  options.start = {parseNumber(argv[2], "START_X"), parseNumber(argv[3], "START_Y"), 0.0};
  options.goal = {parseNumber(argv[4], "GOAL_X"), parseNumber(argv[5], "GOAL_Y"), 0.0};
  for (int i = 6; i < argc; ++i)
  {
    const std::string flag = argv[i];
    if (flag == "--no-simplify")
    {
      options.prm.simplify_path = false;
      continue;
    }
    if (flag == "--allow-unknown")
    {
      options.inflation.allow_unknown = true;
      continue;
    }
    if (i + 1 >= argc)
      throw std::invalid_argument(flag + ": expects a value");
    const std::string value = argv[++i];
    if (flag == "--radius")
      options.inflation.robot_radius = parseNumber(value, flag);
    else if (flag == "--output")
      options.output = value;
    else if (flag == "--samples")
      options.prm.num_samples = static_cast<int>(parseNumber(value, flag));
    else if (flag == "--max-samples")
      options.prm.max_samples = static_cast<int>(parseNumber(value, flag));
    else if (flag == "--neighbors")
      options.prm.max_neighbors = static_cast<int>(parseNumber(value, flag));
    else if (flag == "--connection-radius")
      options.prm.connection_radius = parseNumber(value, flag);
    else if (flag == "--seed")
      options.prm.seed = static_cast<int>(parseNumber(value, flag));
    else
      throw std::invalid_argument("unknown option " + flag);
  }
  return options;
}

/// Draws map-frame geometry onto an image of the grid, row 0 at the top.
class PlanPicture
{
public:
  PlanPicture(const OccupancyGrid& map, const OccupancyGrid& inflated)
      : map_(map),
        scale_(std::max(1, kMinimumImageSize / std::max(1, std::max(map.width(), map.height())))),
        image_(map.width() * scale_, map.height() * scale_)
  {
    for (int row = 0; row < map.height(); ++row)
      for (int col = 0; col < map.width(); ++col)
        fillCell(col, row, cellColour(map.at({col, row}), inflated.at({col, row})));
  }

  void line(const Point2D& a, const Point2D& b, const std::uint8_t (&rgb)[3])
  {
    double ax, ay, bx, by;
    toPixel(a, ax, ay);
    toPixel(b, bx, by);
    visitSupercoverCells(ax, ay, bx, by,
                         [&](const CellIndex& pixel)
                         {
                           image_.set(pixel.col, pixel.row, rgb[0], rgb[1], rgb[2]);
                           return true;
                         });
  }

  void dot(const Point2D& p, int radius, const std::uint8_t (&rgb)[3])
  {
    double x, y;
    toPixel(p, x, y);
    for (int dy = -radius; dy <= radius; ++dy)
      for (int dx = -radius; dx <= radius; ++dx)
        if (dx * dx + dy * dy <= radius * radius)
          image_.set(static_cast<int>(x) + dx, static_cast<int>(y) + dy, rgb[0], rgb[1], rgb[2]);
  }

  const RgbImage& image() const { return image_; }

private:
  struct Colour
  {
    std::uint8_t r, g, b;
  };

  static Colour cellColour(std::int8_t map_value, std::int8_t inflated_value)
  {
    if (map_value == kUnknownCell)
      return {160, 160, 160};
    if (inflated_value == kOccupiedCell)
      return {0, 0, 0};
    if (inflated_value == kInflatedCell)
      return {250, 200, 140};
    return {255, 255, 255};
  }

  void fillCell(int col, int row, const Colour& colour)
  {
    const int top = (map_.height() - 1 - row) * scale_;
    for (int y = top; y < top + scale_; ++y)
      for (int x = col * scale_; x < (col + 1) * scale_; ++x)
        image_.set(x, y, colour.r, colour.g, colour.b);
  }

  void toPixel(const Point2D& p, double& x, double& y) const
  {
    double grid_x, grid_y;
    map_.worldToGrid(p.x, p.y, grid_x, grid_y);
    x = grid_x * scale_;
    y = (map_.height() - grid_y) * scale_;
  }

  const OccupancyGrid& map_;
  int scale_;
  RgbImage image_;
};

int run(int argc, char** argv)
{
  const Options options = parseOptions(argc, argv);
  const OccupancyGrid map = loadAnyMap(options.map_file);
  PrmPlanner planner(map, options.inflation, options.prm);

  const auto build_begin = std::chrono::steady_clock::now();
  planner.buildRoadmap();
  const auto query_begin = std::chrono::steady_clock::now();
  const PlanResult result = planner.plan(options.start, options.goal);
  const auto query_end = std::chrono::steady_clock::now();
  const auto seconds = [](auto a, auto b) { return std::chrono::duration<double>(b - a).count(); };

  std::cout << "map: " << options.map_file << " (" << map.width() << " x " << map.height()
            << " cells at " << map.resolution() << " m), robot_radius "
            << options.inflation.robot_radius << " m\n"
            << "roadmap: " << result.roadmap_nodes << " nodes, " << result.roadmap_edges
            << " edges, built in " << seconds(build_begin, query_begin) << " s, grown "
            << result.roadmap_growths << " times during the query\n"
            << "query: " << seconds(query_begin, query_end) << " s\n";
  if (result.success)
  {
    std::cout << "path: " << result.waypoints.size() << " waypoints, length " << result.length
              << " m\n";
    for (const Pose2D& waypoint : result.waypoints)
      std::cout << "  (" << waypoint.x << ", " << waypoint.y << ", " << waypoint.theta << ")\n";
  }
  else
    std::cout << "no path: " << result.failure_reason << "\n";

  PlanPicture picture(map, planner.inflatedMap());
  const std::uint8_t edge_colour[3] = {150, 180, 230};
  const std::uint8_t node_colour[3] = {30, 80, 200};
  const std::uint8_t path_colour[3] = {220, 30, 30};
  const std::uint8_t start_colour[3] = {0, 170, 0};
  const std::uint8_t goal_colour[3] = {200, 0, 200};
  const std::vector<Point2D> nodes = planner.roadmapNodes();
  for (const auto& edge : planner.roadmapEdges())
    picture.line(nodes[edge.first], nodes[edge.second], edge_colour);
  for (const Point2D& node : nodes)
    picture.dot(node, 1, node_colour);
  for (std::size_t i = 1; i < result.waypoints.size(); ++i)
    picture.line({result.waypoints[i - 1].x, result.waypoints[i - 1].y},
                 {result.waypoints[i].x, result.waypoints[i].y}, path_colour);
  picture.dot({options.start.x, options.start.y}, 4, start_colour);
  picture.dot({options.goal.x, options.goal.y}, 4, goal_colour);
  writePng(options.output, picture.image());
  std::cout << "picture: " << options.output << "\n";
  return result.success ? 0 : 2;
}
}  // namespace
}  // namespace diff_drive_nav

int main(int argc, char** argv)
{
  try
  {
    return diff_drive_nav::run(argc, argv);
  }
  catch (const std::exception& error)
  {
    std::cerr << "plan_map: " << error.what() << "\n";
    diff_drive_nav::printUsage();
    return 1;
  }
}
