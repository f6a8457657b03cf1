#include "diff_drive_nav/ros/node_main.h"
#include "diff_drive_nav/ros/trajectory_generator_node.h"

int main(int argc, char** argv)
{
  return diff_drive_nav::runNode<diff_drive_nav::TrajectoryGeneratorNode>(argc, argv,
                                                                          "trajectory_generator");
}
