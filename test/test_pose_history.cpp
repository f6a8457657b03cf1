// The simulator's records of its true pose: the history map -> odom is computed from (nearest
// pose to a stamp, bounded span) and the trail (spacing, bounded length).
#include <gtest/gtest.h>

#include "expect_rejected.h"

#include <cmath>
#include <stdexcept>

#include "diff_drive_nav/core/pose_history.h"

namespace diff_drive_nav
{
namespace
{
/// A physics step of about the simulator's 400 Hz that is exact in binary, so that stamps and
/// their differences are exact too [s].
constexpr double kDt = 1.0 / 256.0;
constexpr double kExact = 0.0;  // poses are copied, not computed

/// A robot driving along x at 1 m/s: x = t.
Pose2D poseAt(double t)
{
  return {t, 0.0, 0.1 * t};
}

TEST(PoseHistory, NearestPoseToAStampAndTheEndsBeyondIt)
{
  PoseHistory history(2.0);
  EXPECT_THROW(history.at(0.0), std::logic_error);
  for (int i = 0; i <= 10; ++i)
    history.add(i * kDt, poseAt(i * kDt));
  EXPECT_NEAR(history.at(3 * kDt).x, 3 * kDt, kExact);
  EXPECT_NEAR(history.at(3.4 * kDt).x, 3 * kDt, kExact);  // nearer to step 3
  EXPECT_NEAR(history.at(3.6 * kDt).x, 4 * kDt, kExact);  // nearer to step 4
  EXPECT_NEAR(history.at(3.5 * kDt).x, 4 * kDt, kExact);  // a tie: the later one
  EXPECT_NEAR(history.at(-1.0).x, 0.0, kExact);           // before it: the oldest
  EXPECT_NEAR(history.at(5.0).x, 10 * kDt, kExact);       // after it: the newest
  EXPECT_NEAR(history.at(5.0).theta, 0.1 * 10 * kDt, kExact);
}

TEST(PoseHistory, ReachesBackTheSpanAndKeepsTheLastTwo)
{
  PoseHistory history(0.5);
  for (int i = 0; i <= 256; ++i)  // 1 s
    history.add(i * kDt, poseAt(i * kDt));
  // 0.5 s back from 1 s: the poses of 0.5 s .. 1 s, 129 of them.
  EXPECT_EQ(history.size(), 129u);
  EXPECT_NEAR(history.at(0.0).x, 0.5, kExact);
  // After a gap longer than the span, the pose before the gap still stays.
  history.add(10.0, poseAt(10.0));
  EXPECT_EQ(history.size(), 2u);
  EXPECT_NEAR(history.at(1.0).x, 1.0, kExact);
  EXPECT_THROW(PoseHistory(0.0), std::invalid_argument);
}

TEST(PoseTrail, KeepsAPoseEverySpacingAndTheFirst)
{
  PoseTrailParams params;
  params.spacing = 0.1;
  PoseTrail trail(params);
  EXPECT_TRUE(trail.add(0.0, {0.0, 0.0, 0.0}));
  EXPECT_FALSE(trail.add(1.0, {0.06, 0.0, 0.0}));
  EXPECT_FALSE(trail.add(2.0, {0.0, 0.0, 3.0}));   // turning on the spot leaves no trail
  EXPECT_TRUE(trail.add(3.0, {0.06, 0.08, 1.0}));  // 0.1 m from the first
  ASSERT_EQ(trail.poses().size(), 2u);
  EXPECT_NEAR(trail.poses()[1].time, 3.0, kExact);
  EXPECT_NEAR(trail.poses()[1].pose.theta, 1.0, kExact);
}

TEST(PoseTrail, DecimatesTheOlderHalfBeyondItsLength)
{
  PoseTrailParams params;
  params.spacing = 0.01;
  params.max_poses = 100;
  PoseTrail trail(params);
  for (int i = 0; i < 100; ++i)
    ASSERT_TRUE(trail.add(i, {0.02 * i, 0.0, 0.0}));
  EXPECT_EQ(trail.poses().size(), 100u);
  trail.add(100.0, {2.0, 0.0, 0.0});  // the 101st: every second one of the oldest 50 goes
  ASSERT_EQ(trail.poses().size(), 76u);
  EXPECT_NEAR(trail.poses()[0].time, 0.0, kExact);
  EXPECT_NEAR(trail.poses()[1].time, 2.0, kExact);
  EXPECT_NEAR(trail.poses()[24].time, 48.0, kExact);
  EXPECT_NEAR(trail.poses()[25].time, 50.0, kExact);  // the newer half as it was
  EXPECT_NEAR(trail.poses()[26].time, 51.0, kExact);
  EXPECT_NEAR(trail.poses().back().time, 100.0, kExact);
}

TEST(PoseTrail, ALongDriveStaysWithinMaxPosesAndKeepsItsStartAndRecentWay)
{
  PoseTrailParams params;
  params.spacing = 0.01;
  params.max_poses = 200;
  PoseTrail trail(params);
  for (int i = 0; i <= 100000; ++i)  // 2 km
  {
    trail.add(i, {0.02 * i, 0.0, 0.0});
    ASSERT_LE(trail.poses().size(), 200u) << "pose " << i;
  }
  EXPECT_GE(trail.poses().size(), 150u);
  EXPECT_NEAR(trail.poses().front().time, 0.0, kExact);
  EXPECT_NEAR(trail.poses().back().time, 100000.0, kExact);
  // Oldest first, and the most recent 75 at full spacing.
  for (std::size_t k = 1; k < trail.poses().size(); ++k)
    ASSERT_GT(trail.poses()[k].time, trail.poses()[k - 1].time);
  const std::size_t n = trail.poses().size();
  for (std::size_t k = n - 75; k < n; ++k)
    ASSERT_NEAR(trail.poses()[k].time - trail.poses()[k - 1].time, 1.0, kExact) << k;
}

TEST(PoseTrailParams, BadValuesAreNamed)
{
  PoseTrailParams params;
  EXPECT_NO_THROW(params.validate());
  params.spacing = 0.0;
  expectRejected(params, "trail_spacing");
  params = PoseTrailParams();
  params.max_poses = 1;
  expectRejected(params, "trail_max_poses");
  EXPECT_THROW(PoseTrail{params}, std::invalid_argument);
}

}  // namespace
}  // namespace diff_drive_nav
