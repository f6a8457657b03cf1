// The spline of /trajectory as the controller's reference: the adapter, the waypoint goals of the
// point modes, and the whole tracking sequence on a fitted spline with the ideal unicycle.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "diff_drive_nav/core/angles.h"
#include "diff_drive_nav/core/kinematics.h"
#include "diff_drive_nav/core/motion_controller.h"
#include "diff_drive_nav/core/spline_reference.h"

namespace diff_drive_nav
{
namespace
{
constexpr double kExact = 1e-12;

SplineTrajectory lShapedTrajectory(double final_heading)
{
  return fitRestToRestTrajectory({0.0, 4.0, 8.0}, {{0.0, 0.0}, {1.0, 0.0}, {1.0, 1.0}},
                                 final_heading);
}

TEST(WaypointPoses, HeadingsPointToTheNextWaypointAndTheLastIsTheFinalHeading)
{
  const std::vector<Pose2D> poses = waypointPoses(lShapedTrajectory(-1.0));
  ASSERT_EQ(poses.size(), 3u);
  EXPECT_NEAR(poses[0].x, 0.0, kExact);
  EXPECT_NEAR(poses[0].theta, 0.0, kExact);  // towards (1, 0)
  EXPECT_NEAR(poses[1].x, 1.0, kExact);
  EXPECT_NEAR(poses[1].theta, M_PI / 2.0, kExact);  // towards (1, 1)
  EXPECT_NEAR(poses[2].y, 1.0, kExact);
  EXPECT_NEAR(poses[2].theta, -1.0, kExact);
}

TEST(SplineReference, MatchesTheSplineEvaluation)
{
  const SplineTrajectory spline = lShapedTrajectory(0.0);
  const SplineReference reference(spline);
  EXPECT_NEAR(reference.duration(), 8.0, kExact);
  for (const double t : {0.0, 1.3, 4.0, 7.9, 8.0})
  {
    const TrajectoryPoint point = spline.evaluate(t);
    const ReferenceState state = reference.at(t);
    EXPECT_NEAR(state.pose.x, point.position.x(), kExact);
    EXPECT_NEAR(state.pose.y, point.position.y(), kExact);
    EXPECT_NEAR(state.pose.theta, point.heading, kExact);
    EXPECT_NEAR(state.v, point.linear_speed, kExact);
    EXPECT_NEAR(state.omega, point.angular_speed, kExact);
  }
}

TEST(SplineReference, TrackedFromRestToTheGoalPose)
{
  // The robot starts on the first waypoint facing the spline's start heading and ends within
  // the default tolerances at the last waypoint with the final heading.
  const double final_heading = M_PI;
  const SplineTrajectory spline = lShapedTrajectory(final_heading);
  const ControllerParams params;
  MotionController controller(params);
  controller.setTrajectory(std::make_shared<SplineReference>(spline), 0.0, final_heading);
  constexpr double kPeriod = 0.02;
  constexpr double kTrackingBound = 0.01;  // ideal actuation: well below a centimetre
  Pose2D pose{0.0, 0.0, spline.evaluate(0.0).heading};
  ControllerOutput output;
  for (int i = 0; i < 1000; ++i)
  {
    output = controller.update(pose, i * kPeriod);
    if (output.phase == ControlPhase::kTracking)
    {
      EXPECT_LT(std::hypot(output.tracking.e1, output.tracking.e2), kTrackingBound);
    }
    pose = integrateUnicycle(pose, output.command, kPeriod);
  }
  EXPECT_TRUE(output.goal_reached);
  EXPECT_LT(std::hypot(pose.x - 1.0, pose.y - 1.0), params.xy_tolerance);
  EXPECT_LT(std::abs(angleDifference(pose.theta, final_heading)), params.yaw_tolerance);
}

}  // namespace
}  // namespace diff_drive_nav
