#include <gtest/gtest.h>

#include "expect_rejected.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "diff_drive_nav/ros/trajectory_conversions.h"

namespace diff_drive_nav
{
namespace
{
/// The conversion copies doubles: nothing may change.
constexpr double kCopyTolerance = 0.0;

SplineTrajectory cornerTrajectory()
{
  return fitRestToRestTrajectory({0.0, 1.5, 4.0}, {{0.0, 0.0}, {1.0, 0.2}, {1.4, 1.5}}, 1.2);
}

TEST(TrajectoryConversions, MessageCarriesTheCoefficientsInSegmentOrder)
{
  const SplineTrajectory trajectory = cornerTrajectory();
  const Trajectory msg = toMsg(trajectory, "map", ros::Time(12.5));
  EXPECT_EQ(msg.header.frame_id, "map");
  EXPECT_NEAR(msg.start_time.toSec(), 12.5, kCopyTolerance);
  ASSERT_EQ(msg.knot_times.size(), 3u);
  ASSERT_EQ(msg.x_coefficients.size(), 8u);
  ASSERT_EQ(msg.y_coefficients.size(), 8u);
  const CubicSegment& second_y = trajectory.y().segments()[1];
  EXPECT_NEAR(msg.y_coefficients[4], second_y.a, kCopyTolerance);
  EXPECT_NEAR(msg.y_coefficients[5], second_y.b, kCopyTolerance);
  EXPECT_NEAR(msg.y_coefficients[6], second_y.c, kCopyTolerance);
  EXPECT_NEAR(msg.y_coefficients[7], second_y.d, kCopyTolerance);
  EXPECT_NEAR(msg.final_heading, 1.2, kCopyTolerance);
}

TEST(TrajectoryConversions, RoundTripIsExact)
{
  const SplineTrajectory original = cornerTrajectory();
  const SplineTrajectory copy = fromMsg(toMsg(original, "map", ros::Time(3.0)));
  ASSERT_EQ(copy.segmentCount(), original.segmentCount());
  EXPECT_NEAR(copy.finalHeading(), original.finalHeading(), kCopyTolerance);
  for (double t = -0.5; t <= 4.5; t += 0.1)
  {
    const TrajectoryPoint a = original.evaluate(t), b = copy.evaluate(t);
    EXPECT_NEAR((a.position - b.position).norm(), 0.0, kCopyTolerance) << "t = " << t;
    EXPECT_NEAR((a.velocity - b.velocity).norm(), 0.0, kCopyTolerance) << "t = " << t;
    EXPECT_NEAR(a.heading, b.heading, kCopyTolerance) << "t = " << t;
  }
}

TEST(TrajectoryConversions, EmptyTrajectoryIsAnEmptyMessage)
{
  const Trajectory msg = toMsg(SplineTrajectory(), "map", ros::Time(1.0));
  EXPECT_TRUE(msg.knot_times.empty());
  EXPECT_TRUE(msg.x_coefficients.empty());
  EXPECT_TRUE(fromMsg(msg).empty());
  EXPECT_TRUE(fromMsg(Trajectory()).empty());
}

void expectRejected(const Trajectory& msg, const std::string& named)
{
  expectInvalidArgumentNaming([&msg] { fromMsg(msg); }, named);
}

TEST(TrajectoryConversions, RejectsMalformedMessagesNamingTheField)
{
  const Trajectory good = toMsg(cornerTrajectory(), "map", ros::Time(1.0));
  Trajectory msg = good;
  msg.x_coefficients.pop_back();
  expectRejected(msg, "x_coefficients");
  msg = good;
  msg.y_coefficients.push_back(0.0);
  expectRejected(msg, "y_coefficients");
  msg = good;
  msg.knot_times[2] = msg.knot_times[1];
  expectRejected(msg, "knot times");
  msg = good;
  msg.knot_times[0] = 0.5;
  expectRejected(msg, "first knot");
  msg = good;
  msg.x_coefficients[3] = std::nan("");
  expectRejected(msg, "not finite");
  msg = good;
  msg.knot_times.resize(1);
  expectRejected(msg, "knot_times");
}

}  // namespace
}  // namespace diff_drive_nav
