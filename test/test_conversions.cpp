#include <gtest/gtest.h>

#include "expect_rejected.h"

#include <cmath>
#include <cstdlib>
#include <cstring>

#include "diff_drive_nav/ros/conversions.h"
#include "diff_drive_nav/ros/node_main.h"

namespace diff_drive_nav
{
namespace
{
geometry_msgs::Quaternion quaternion(double x, double y, double z, double w)
{
  geometry_msgs::Quaternion q;
  q.x = x;
  q.y = y;
  q.z = z;
  q.w = w;
  return q;
}

/// (0, 0, 1e200, 1e200) is a rotation by pi/2 about z at a huge scale; its
/// squared norm overflows, and tf2 alone read it as the identity (yaw 0).
TEST(Conversions, YawOfAnUnnormalisedQuaternionAtAnyScale)
{
  for (const double scale : {1e-200, 1e-10, 1.0, 3.0, 1e10, 1e200, 1e307})
  {
    EXPECT_NEAR(yawFromQuaternion(quaternion(0.0, 0.0, scale, scale)), M_PI / 2.0, 1e-12) << scale;
    EXPECT_NEAR(yawFromQuaternion(quaternion(0.0, 0.0, -scale, scale)), -M_PI / 2.0, 1e-12)
        << scale;
    EXPECT_NEAR(yawFromQuaternion(quaternion(0.0, 0.0, 0.0, scale)), 0.0, 1e-12) << scale;
  }
}

TEST(Conversions, QuaternionWithoutAYawGivesNaN)
{
  EXPECT_TRUE(std::isnan(yawFromQuaternion(quaternion(0.0, 0.0, 0.0, 0.0))));
  EXPECT_TRUE(std::isnan(yawFromQuaternion(quaternion(0.0, 0.0, NAN, 1.0))));
  EXPECT_TRUE(std::isnan(yawFromQuaternion(quaternion(0.0, 0.0, INFINITY, 1.0))));
  EXPECT_TRUE(std::isnan(yawFromQuaternion(quaternion(0.0, 0.0, 1e308, -1e308 * 10))));
}

nav_msgs::OccupancyGrid gridMsg(std::uint32_t width, std::uint32_t height)
{
  nav_msgs::OccupancyGrid msg;
  msg.info.resolution = 0.05f;
  msg.info.width = width;
  msg.info.height = height;
  msg.info.origin.orientation.w = 1.0;
  return msg;
}

/// This message killed three nodes with std::bad_alloc, since the
/// conversion allocated width x height cells before checking the data length.
TEST(Conversions, GridClaimingTwoToTheSixtyTwoCellsIsRefusedWithoutAllocating)
{
  const nav_msgs::OccupancyGrid msg = gridMsg(2147483647u, 2147483647u);
  expectInvalidArgumentNaming([&msg] { fromMsg(msg); }, "more than the limit of 100000000 cells");
  // Beyond int: width 2^32 - 1 was cast to int -1 before.
  expectInvalidArgumentNaming([] { fromMsg(gridMsg(4294967295u, 1u)); }, "more than the limit");
}

TEST(Conversions, GridFaultsAreRefusedByName)
{
  expectInvalidArgumentNaming([] { fromMsg(gridMsg(0, 10)); }, "empty");
  nav_msgs::OccupancyGrid msg = gridMsg(4, 3);
  msg.data.assign(11, 0);
  expectInvalidArgumentNaming([&msg] { fromMsg(msg); }, "11 cell values for a 4 x 3 grid");
  msg.data.assign(12, 0);
  msg.info.origin.position.y = NAN;
  expectInvalidArgumentNaming([&msg] { fromMsg(msg); }, "origin");
  msg.info.origin.position.y = 0.0;
  msg.info.origin.orientation.w = 0.0;  // no rotation at all
  expectInvalidArgumentNaming([&msg] { fromMsg(msg); }, "origin");
  msg.info.origin.orientation.w = 1.0;
  msg.info.resolution = 1e-6f;
  expectInvalidArgumentNaming([&msg] { fromMsg(msg); }, "resolution");
}

TEST(Conversions, ValidGridIsCopied)
{
  nav_msgs::OccupancyGrid msg = gridMsg(4, 3);
  msg.info.origin.position.x = -1.5;
  msg.info.origin.orientation = quaternionFromYaw(0.25);
  msg.data.assign(12, 0);
  msg.data[5] = 100;
  const OccupancyGrid grid = fromMsg(msg);
  EXPECT_EQ(grid.width(), 4);
  EXPECT_EQ(grid.height(), 3);
  EXPECT_NEAR(grid.origin().x, -1.5, 0.0);
  EXPECT_NEAR(grid.origin().theta, 0.25, 1e-12);
  EXPECT_EQ(grid.at({1, 1}), 100);
}

TEST(Conversions, MarkerPointAndColour)
{
  const geometry_msgs::Point p = toPointMsg(-1.5, 2.25);
  EXPECT_EQ(p.x, -1.5);
  EXPECT_EQ(p.y, 2.25);
  EXPECT_EQ(p.z, 0.0);
  const std_msgs::ColorRGBA c = colorMsg(0.1f, 0.3f, 0.9f, 0.8f);
  EXPECT_EQ(c.r, 0.1f);
  EXPECT_EQ(c.g, 0.3f);
  EXPECT_EQ(c.b, 0.9f);
  EXPECT_EQ(c.a, 0.8f);
}

TEST(Conversions, PointsMarker)
{
  const visualization_msgs::Marker m =
      pointsMarker("map", ros::Time(12.5), "nodes", 0.04, colorMsg(0.1f, 0.3f, 0.9f, 0.8f));
  EXPECT_EQ(m.header.frame_id, "map");
  EXPECT_EQ(m.header.stamp, ros::Time(12.5));
  EXPECT_EQ(m.ns, "nodes");
  EXPECT_EQ(m.type, visualization_msgs::Marker::POINTS);
  EXPECT_EQ(m.action, visualization_msgs::Marker::ADD);
  EXPECT_EQ(m.pose.orientation.w, 1.0);
  EXPECT_EQ(m.scale.x, 0.04);
  EXPECT_EQ(m.scale.y, 0.04);
  EXPECT_EQ(m.color.b, 0.9f);
  EXPECT_TRUE(m.points.empty());
}

#if defined(__GLIBC__)
/// Every node (runNode): a block of a message's size freed at every publication gets pages of its
/// own each time. Without keepLargeBlocksOutOfTheHeap glibc moves its mmap threshold above the
/// first such block once it is freed, and from the second on they come from the heap (the
/// simulator's memory grew by steps of its ~trail message and stayed).
TEST(NodeMain, ABlockOfAMessagesSizeFreedAgainAndAgainIsNeverTakenFromTheHeap)
{
  keepLargeBlocksOutOfTheHeap();
  constexpr std::size_t kMessage = 400 * 1024;  // a ~trail message of 4000 poses, unserialized
  for (int i = 0; i < 3; ++i)
  {
    const struct mallinfo2 before = mallinfo2();
    char* block = static_cast<char*>(std::malloc(kMessage));
    ASSERT_NE(block, nullptr);
    std::memset(block, 1, kMessage);
    asm volatile("" : : "g"(block) : "memory");  // the block is used: not optimised away
    const struct mallinfo2 during = mallinfo2();
    EXPECT_GE(during.hblkhd - before.hblkhd, kMessage) << "block " << i << " is in the heap";
    std::free(block);
  }
}
#endif

}  // namespace
}  // namespace diff_drive_nav
