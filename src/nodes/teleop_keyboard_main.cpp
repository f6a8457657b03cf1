#include "diff_drive_nav/ros/node_main.h"
#include "diff_drive_nav/ros/teleop_keyboard_node.h"

int main(int argc, char** argv)
{
  return diff_drive_nav::runNode<diff_drive_nav::TeleopKeyboardNode>(argc, argv, "teleop_keyboard");
}
