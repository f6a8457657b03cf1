// save_map: map_server's map_saver for this package. Waits for one nav_msgs/OccupancyGrid on
// `map` (remappable, e.g. map:=/other) and writes it as <name>.yaml + <name>.pgm, which
// map_publisher and map_server load back cell for cell.
//   rosrun diff_drive_nav save_map -f NAME [--timeout SECONDS]
#include <nav_msgs/OccupancyGrid.h>
#include <ros/ros.h>

#include <cstdlib>
#include <iostream>
#include <string>

#include "diff_drive_nav/io/map_saver.h"
#include "diff_drive_nav/ros/conversions.h"

namespace
{
int usage(const std::string& problem)
{
  std::cerr << "save_map: " << problem
            << "\nusage: rosrun diff_drive_nav save_map [-f NAME] [--timeout SECONDS] "
               "[map:=TOPIC]\n  writes NAME.yaml and NAME.pgm (default NAME: map) from the "
               "next message on the map topic\n";
  return 2;
}
}  // namespace

int main(int argc, char** argv)
{
  ros::init(argc, argv, "save_map", ros::init_options::AnonymousName);
  std::string name = "map";
  double timeout = 10.0;
  for (int i = 1; i < argc; ++i)
  {
    const std::string arg = argv[i];
    if ((arg == "-f" || arg == "--file") && i + 1 < argc)
      name = argv[++i];
    else if (arg == "--timeout" && i + 1 < argc)
    {
      char* end = nullptr;
      timeout = std::strtod(argv[++i], &end);
      if (*end != '\0' || !(timeout > 0.0))
        return usage(std::string("--timeout ") + argv[i] + ": must be a positive number");
    }
    else if (arg == "-h" || arg == "--help")
      return usage("help");
    else
      return usage("unknown argument " + arg);
  }
  ros::NodeHandle nh;
  nav_msgs::OccupancyGrid::ConstPtr map;
  const ros::Subscriber subscriber = nh.subscribe<nav_msgs::OccupancyGrid>(
      "map", 1, [&map](const nav_msgs::OccupancyGrid::ConstPtr& msg) { map = msg; });
  std::cout << "save_map: waiting for a map on " << subscriber.getTopic() << std::endl;
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(timeout);
  while (ros::ok() && !map && ros::WallTime::now() < deadline)
  {
    ros::spinOnce();
    ros::WallDuration(0.01).sleep();
  }
  if (!map)
  {
    std::cerr << "save_map: no map on " << subscriber.getTopic() << " within " << timeout << " s\n";
    return 1;
  }
  try
  {
    const diff_drive_nav::OccupancyGrid grid = diff_drive_nav::fromMsg(*map);
    const std::string yaml = diff_drive_nav::saveMapYaml(grid, name);
    std::cout << "save_map: wrote " << yaml << " and " << name << ".pgm (" << grid.width() << " x "
              << grid.height() << " cells at " << grid.resolution() << " m/cell)" << std::endl;
  }
  catch (const std::exception& error)
  {
    std::cerr << "save_map: " << error.what() << "\n";
    return 1;
  }
  return 0;
}
