#include "diff_drive_nav/ros/node_main.h"
#include "diff_drive_nav/ros/simulator_node.h"

int main(int argc, char** argv)
{
  return diff_drive_nav::runNode<diff_drive_nav::SimulatorNode>(argc, argv, "simulator");
}
