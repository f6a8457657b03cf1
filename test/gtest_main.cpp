// The main() of the ROS-free unit test executables (catkin's gtest links no gtest_main).
#include <gtest/gtest.h>

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
