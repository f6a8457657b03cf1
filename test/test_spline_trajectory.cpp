#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "diff_drive_nav/core/angles.h"
#include "diff_drive_nav/core/spline_trajectory.h"

namespace diff_drive_nav
{
namespace
{
constexpr double kExactTolerance = 1e-12;
/// Step to approach a rest point from inside, and how close the heading and yaw rate there must
/// come to their limits (both change by O(step) near the ends).
constexpr double kApproachStep = 1e-5;
constexpr double kLimitTolerance = 1e-3;

// x = t, y = t^2 on [0, 1]: v_r = sqrt(1 + 4 t^2), theta_r = atan2(2 t, 1),
// omega_r = (1 * 2 - 2 t * 0) / (1 + 4 t^2).
TEST(SplineTrajectory, DerivesSpeedHeadingAndYawRateFromTheSpline)
{
  const PiecewiseCubic x({0.0, 1.0}, {CubicSegment{0.0, 0.0, 1.0, 0.0}});
  const PiecewiseCubic y({0.0, 1.0}, {CubicSegment{0.0, 1.0, 0.0, 0.0}});
  const SplineTrajectory trajectory(x, y, 0.0);
  EXPECT_NEAR(trajectory.duration(), 1.0, kExactTolerance);
  for (double t = 0.0; t <= 1.0; t += 0.1)
  {
    const TrajectoryPoint point = trajectory.evaluate(t);
    EXPECT_NEAR(point.position.x(), t, kExactTolerance);
    EXPECT_NEAR(point.position.y(), t * t, kExactTolerance);
    EXPECT_NEAR(point.velocity.y(), 2.0 * t, kExactTolerance);
    EXPECT_NEAR(point.acceleration.y(), 2.0, kExactTolerance);
    EXPECT_NEAR(point.linear_speed, std::sqrt(1.0 + 4.0 * t * t), kExactTolerance);
    EXPECT_NEAR(point.heading, std::atan2(2.0 * t, 1.0), kExactTolerance);
    EXPECT_NEAR(point.angular_speed, 2.0 / (1.0 + 4.0 * t * t), kExactTolerance);
  }
}

TEST(SplineTrajectory, StartsAndEndsAtRestOnTheWaypoints)
{
  const std::vector<Eigen::Vector2d> waypoints = {{0.0, 0.0}, {1.0, 0.5}, {2.0, 2.0}};
  const SplineTrajectory trajectory = fitRestToRestTrajectory({0.0, 2.0, 5.0}, waypoints, 0.3);
  for (std::size_t i = 0; i < waypoints.size(); ++i)
    EXPECT_NEAR((trajectory.waypoint(i) - waypoints[i]).norm(), 0.0, kExactTolerance);
  EXPECT_NEAR(trajectory.evaluate(0.0).linear_speed, 0.0, kExactTolerance);
  EXPECT_NEAR(trajectory.evaluate(5.0).linear_speed, 0.0, kExactTolerance);
  EXPECT_NEAR(trajectory.finalHeading(), 0.3, kExactTolerance);
}

TEST(SplineTrajectory, HeadingOfAStraightLineIsDefinedAtRest)
{
  const SplineTrajectory trajectory =
      fitRestToRestTrajectory({0.0, 1.0, 3.0}, {{0.0, 0.0}, {-1.0, -1.0}, {-3.0, -3.0}}, 0.0);
  const double expected = -0.75 * M_PI;
  for (double t : {-1.0, 0.0, 0.5, 1.0, 2.9, 3.0, 4.0})
  {
    EXPECT_NEAR(angleDifference(trajectory.evaluate(t).heading, expected), 0.0, kExactTolerance)
        << "t = " << t;
    EXPECT_NEAR(trajectory.evaluate(t).angular_speed, 0.0, kExactTolerance) << "t = " << t;
  }
}

// Around a corner the robot leaves along +x-ish and arrives along +y-ish; at the rest points the
// heading and yaw rate must be the limits of their values just inside.
TEST(SplineTrajectory, HeadingAndYawRateAtRestAreTheLimitsFromInside)
{
  const SplineTrajectory trajectory =
      fitRestToRestTrajectory({0.0, 2.0, 4.0}, {{0.0, 0.0}, {1.0, 0.2}, {1.4, 1.5}}, 0.0);
  const double end = trajectory.duration();
  const TrajectoryPoint start = trajectory.evaluate(0.0);
  const TrajectoryPoint leaving = trajectory.evaluate(kApproachStep);
  EXPECT_NEAR(angleDifference(start.heading, leaving.heading), 0.0, kLimitTolerance);
  EXPECT_NEAR(start.angular_speed, leaving.angular_speed, kLimitTolerance);
  const TrajectoryPoint finish = trajectory.evaluate(end);
  const TrajectoryPoint arriving = trajectory.evaluate(end - kApproachStep);
  EXPECT_NEAR(angleDifference(finish.heading, arriving.heading), 0.0, kLimitTolerance);
  EXPECT_NEAR(finish.angular_speed, arriving.angular_speed, kLimitTolerance);
  // Arriving heading points from the second-to-last waypoint's side towards the goal (up).
  EXPECT_GT(std::sin(finish.heading), 0.5);
}

TEST(SplineTrajectory, IsClampedAtRestOutsideItsDuration)
{
  const SplineTrajectory trajectory =
      fitRestToRestTrajectory({0.0, 2.0, 4.0}, {{0.0, 0.0}, {1.0, 0.2}, {1.4, 1.5}}, 0.0);
  const TrajectoryPoint before = trajectory.evaluate(-3.0);
  EXPECT_NEAR((before.position - Eigen::Vector2d(0.0, 0.0)).norm(), 0.0, kExactTolerance);
  EXPECT_NEAR(before.velocity.norm() + before.acceleration.norm(), 0.0, kExactTolerance);
  EXPECT_NEAR(before.linear_speed, 0.0, kExactTolerance);
  EXPECT_NEAR(before.angular_speed, 0.0, kExactTolerance);
  EXPECT_NEAR(before.heading, trajectory.evaluate(0.0).heading, kExactTolerance);
  const TrajectoryPoint after = trajectory.evaluate(10.0);
  EXPECT_NEAR((after.position - Eigen::Vector2d(1.4, 1.5)).norm(), 0.0, kExactTolerance);
  EXPECT_NEAR(after.acceleration.norm(), 0.0, kExactTolerance);
  EXPECT_NEAR(after.angular_speed, 0.0, kExactTolerance);
  EXPECT_NEAR(after.heading, trajectory.evaluate(4.0).heading, kExactTolerance);
}

TEST(SplineTrajectory, DefaultIsEmpty)
{
  const SplineTrajectory trajectory;
  EXPECT_TRUE(trajectory.empty());
  EXPECT_NEAR(trajectory.duration(), 0.0, kExactTolerance);
}

TEST(SplineTrajectory, RejectsInconsistentAxes)
{
  const PiecewiseCubic x({0.0, 1.0}, {CubicSegment{}});
  const PiecewiseCubic y({0.0, 2.0}, {CubicSegment{}});
  const PiecewiseCubic late({1.0, 2.0}, {CubicSegment{}});
  EXPECT_THROW(SplineTrajectory(x, y, 0.0), std::invalid_argument);
  EXPECT_THROW(SplineTrajectory(late, late, 0.0), std::invalid_argument);
  EXPECT_THROW(SplineTrajectory(x, x, std::numeric_limits<double>::quiet_NaN()),
               std::invalid_argument);
  const PiecewiseCubic bad({0.0, 1.0}, {CubicSegment{std::nan(""), 0.0, 0.0, 0.0}});
  EXPECT_THROW(SplineTrajectory(bad, x, 0.0), std::invalid_argument);
  EXPECT_THROW(fitRestToRestTrajectory({0.0, 1.0}, {{0.0, 0.0}}, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace diff_drive_nav
