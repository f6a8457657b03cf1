#include "diff_drive_nav/ros/node_main.h"
#include "diff_drive_nav/ros/prm_planner_node.h"

int main(int argc, char** argv)
{
  return diff_drive_nav::runNode<diff_drive_nav::PrmPlannerNode>(argc, argv, "prm_planner");
}
