#include "diff_drive_nav/ros/move_base_node.h"
#include "diff_drive_nav/ros/node_main.h"

int main(int argc, char** argv)
{
  return diff_drive_nav::runNode<diff_drive_nav::MoveBaseNode>(argc, argv, "move_base");
}
