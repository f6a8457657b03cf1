#include "diff_drive_nav/ros/explorer_node.h"
#include "diff_drive_nav/ros/node_main.h"

int main(int argc, char** argv)
{
  return diff_drive_nav::runNode<diff_drive_nav::ExplorerNode>(argc, argv, "explorer");
}
