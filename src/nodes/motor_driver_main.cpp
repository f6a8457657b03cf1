#include "diff_drive_nav/ros/motor_driver_node.h"
#include "diff_drive_nav/ros/node_main.h"

int main(int argc, char** argv)
{
  return diff_drive_nav::runNode<diff_drive_nav::MotorDriverNode>(argc, argv, "motor_driver");
}
