#include <gtest/gtest.h>

#include "expect_rejected.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "diff_drive_nav/core/time_allocation.h"

namespace diff_drive_nav
{
namespace
{
/// Round-off of the fit and of the final uniform scaling.
constexpr double kRoundOff = 1e-9;
/// Prescribed sampling step for the speed check [s].
constexpr double kCheckStep = 1e-3;
/// |v| near its peak is quadratic in time, so 1 ms samples fall short of it by ~|v''| dt^2.
constexpr double kSampledPeakShortfall = 1e-5;
/// Share of the hand-overs of HandOversKeepPositionVelocityAndAccelerationWithinTheLimits
/// whose acceleration is matched exactly.
constexpr double kMinMatchedShare = 0.85;

std::vector<Eigen::Vector2d> randomWalk(unsigned seed, int count)
{
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> step(0.05, 3.0), turn(-M_PI, M_PI);
  std::vector<Eigen::Vector2d> waypoints = {{0.0, 0.0}};
  double heading = 0.0;
  for (int i = 1; i < count; ++i)
  {
    heading += 0.8 * turn(random);
    const double length = step(random);
    waypoints.push_back(waypoints.back() +
                        length * Eigen::Vector2d(std::cos(heading), std::sin(heading)));
  }
  return waypoints;
}

TEST(TrajectoryLimits, DefaultsAreValid)
{
  EXPECT_NO_THROW(TrajectoryLimits().validate());
}

TEST(TrajectoryLimits, RejectsNonPositiveOrNonFiniteLimits)
{
  for (double bad : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN(),
                     std::numeric_limits<double>::infinity()})
  {
    TrajectoryLimits limits;
    limits.max_linear_speed = bad;
    expectRejected(limits, "max_linear_speed");
    limits = TrajectoryLimits();
    limits.max_angular_speed = bad;
    expectRejected(limits, "max_angular_speed");
    limits = TrajectoryLimits();
    limits.max_acceleration = bad;
    expectRejected(limits, "max_acceleration");
  }
}

void expectWaypointsRejected(const std::vector<Eigen::Vector2d>& waypoints, const std::string& why)
{
  expectInvalidArgumentNaming([&] { fitTimedTrajectory(waypoints, 0.0, TrajectoryLimits()); }, why);
}

TEST(TimeAllocation, RejectsUnusableWaypointsNamingTheProblem)
{
  expectWaypointsRejected({}, "at least two");
  expectWaypointsRejected({{1.0, 1.0}}, "at least two");
  expectWaypointsRejected({{0.0, 0.0}, {1.0, 0.0}, {1.0, 0.0}, {2.0, 0.0}},
                          "waypoints 1 and 2 coincide");
  expectWaypointsRejected({{0.0, 0.0}, {std::nan(""), 0.0}}, "waypoint 1 is not finite");
}

// One segment from rest to rest over distance D in time h is D (3 u^2 - 2 u^3), u = s / h:
// peak speed 1.5 D / h at the middle, peak acceleration 6 D / h^2 at the ends. The shortest
// h is the larger of 1.5 D / v_max and sqrt(6 D / a_max).
TEST(TimeAllocation, OneSegmentTakesTheAnalyticShortestTime)
{
  const std::vector<Eigen::Vector2d> line = {{0.0, 0.0}, {2.0, 0.0}};
  TrajectoryLimits limits;
  limits.max_linear_speed = 0.5;
  limits.max_acceleration = 0.5;
  EXPECT_NEAR(fitTimedTrajectory(line, 0.0, limits).duration(), 1.5 * 2.0 / 0.5, kRoundOff);
  limits.max_acceleration = 0.1;
  EXPECT_NEAR(fitTimedTrajectory(line, 0.0, limits).duration(), std::sqrt(6.0 * 2.0 / 0.1),
              kRoundOff);
}

TEST(TimeAllocation, PeakSpeedIsTheExactMaximumOfTheSegment)
{
  const SplineTrajectory trajectory =
      fitRestToRestTrajectory({0.0, 1.0, 1.5, 4.0}, {{0, 0}, {1, 0.4}, {1.2, 1.5}, {-1, 2}}, 0.0);
  for (std::size_t i = 0; i < trajectory.segmentCount(); ++i)
  {
    const double start = trajectory.knotTimes()[i], end = trajectory.knotTimes()[i + 1];
    double sampled = 0.0;
    for (double t = start; t <= end; t += 1e-4)
      sampled = std::max(sampled, trajectory.evaluate(t).linear_speed);
    const double peak = segmentPeaks(trajectory, i).linear_speed;
    EXPECT_GE(peak, sampled - kRoundOff) << "segment " << i;
    EXPECT_NEAR(peak, sampled, kSampledPeakShortfall) << "segment " << i;
  }
}

// The yaw-rate peak comes from the roots of a quintic, not from samples: it is never below a
// dense sampling and within that sampling's shortfall of it, also on tight turns.
TEST(TimeAllocation, PeakYawRateIsTheExactMaximumOfTheSegment)
{
  const SplineTrajectory trajectory = fitRestToRestTrajectory(
      {0.0, 0.7, 1.2, 2.5, 3.1}, {{0, 0}, {1, 0.1}, {1.1, 0.9}, {0.2, 1.3}, {0.3, 0.2}}, 0.0);
  for (std::size_t i = 0; i < trajectory.segmentCount(); ++i)
  {
    const double start = trajectory.knotTimes()[i], end = trajectory.knotTimes()[i + 1];
    double sampled = 0.0;
    for (double t = start; t <= end; t += 1e-5)
      sampled = std::max(sampled, std::abs(trajectory.evaluate(t).angular_speed));
    const double peak = segmentPeaks(trajectory, i).angular_speed;
    EXPECT_GE(peak, sampled - kRoundOff) << "segment " << i;
    EXPECT_NEAR(peak, sampled, 1e-6 * std::max(1.0, peak)) << "segment " << i;
  }
}

// Cruise: a straight plan with knots every kDefaultKnotSpacing takes at most 5 % more than
// accelerating at a_max to v_max, cruising and braking (L / v_max + v_max / a_max).
TEST(TimeAllocation, StraightPlanCruisesAtTheSpeedLimit)
{
  TrajectoryLimits limits;  // 0.5 m/s, 2 rad/s, 0.5 m/s^2
  for (double length : {2.0, 7.0, 20.0})
  {
    const std::vector<Eigen::Vector2d> plan = densifyWaypoints(
        {{1.0, 2.0}, {1.0 + 0.6 * length, 2.0 + 0.8 * length}}, kDefaultKnotSpacing);
    const SplineTrajectory trajectory = fitTimedTrajectory(plan, 0.0, limits);
    const double bound =
        length / limits.max_linear_speed + limits.max_linear_speed / limits.max_acceleration;
    EXPECT_LE(trajectory.duration(), 1.05 * bound) << length << " m";
    const MotionPeaks peaks = trajectoryPeaks(trajectory);
    EXPECT_LE(peaks.linear_speed, limits.max_linear_speed + kRoundOff);
    EXPECT_LE(peaks.acceleration, limits.max_acceleration + kRoundOff);
    // Half-way it cruises at the limit.
    EXPECT_NEAR(trajectory.evaluate(0.5 * trajectory.duration()).linear_speed,
                limits.max_linear_speed, 0.01);
  }
}

// Short plans are mostly acceleration ramps: 1 m and 2 m straight plans (knots as the trajectory
// generator places them) also take at most 5 % more than L / v_max + v_max / a_max, and stay
// within every limit at every millisecond (before, 1 m took 1.076 x: one 0.25 m segment held the
// whole ramp from rest, and the knot times were only ever stretched).
TEST(TimeAllocation, ShortStraightPlansAreTimedCloseToTheBoundWithinTheLimits)
{
  const TrajectoryLimits limits;  // 0.5 m/s, 2 rad/s, 0.5 m/s^2
  for (double length : {1.0, 2.0})
  {
    const Eigen::Vector2d start(-0.5, 1.0), direction(0.8, -0.6);
    const std::vector<Eigen::Vector2d> plan =
        densifyWaypoints({start, start + length * direction}, kDefaultKnotSpacing);
    const SplineTrajectory trajectory = fitTimedTrajectory(plan, 0.0, limits);
    const double bound =
        length / limits.max_linear_speed + limits.max_linear_speed / limits.max_acceleration;
    EXPECT_LE(trajectory.duration(), 1.05 * bound) << length << " m";
    EXPECT_GE(trajectory.duration(), bound) << length << " m";
    for (std::size_t i = 0; i < plan.size(); ++i)
      EXPECT_NEAR((trajectory.waypoint(i) - plan[i]).norm(), 0.0, kRoundOff);
    const MotionPeaks peaks = trajectoryPeaks(trajectory);
    EXPECT_LE(peaks.linear_speed, limits.max_linear_speed + kRoundOff) << length << " m";
    EXPECT_LE(peaks.acceleration, limits.max_acceleration + kRoundOff) << length << " m";
    EXPECT_LE(peaks.angular_speed, limits.max_angular_speed + kRoundOff) << length << " m";
    for (double t = 0.0; t <= trajectory.duration(); t += kCheckStep)
    {
      const TrajectoryPoint point = trajectory.evaluate(t);
      ASSERT_LE(point.linear_speed, limits.max_linear_speed + kRoundOff)
          << length << " m, " << t << " s";
      ASSERT_LE(point.acceleration.norm(), limits.max_acceleration + kRoundOff)
          << length << " m, " << t << " s";
      ASSERT_LE(std::abs(point.angular_speed), limits.max_angular_speed + kRoundOff)
          << length << " m, " << t << " s";
    }
  }
}

TEST(TimeAllocation, DensifyCutsLongEdgesOnTheEdgeAndLeavesCornersFree)
{
  const std::vector<Eigen::Vector2d> dense =
      densifyWaypoints({{0.0, 0.0}, {2.2, 0.0}, {2.2, 0.3}, {2.2, 3.3}}, 0.5, 1.0);
  // First edge: from the start (no corner) to 1 m before the corner: 1.2 m in 3 pieces of
  // 0.4 m, the first (from rest) in 4 of 0.1 m, then the corner. Second edge (0.3 m, corners at
  // both ends): untouched. Third edge: a point 1 m after the corner, then 2 m to the goal in 4
  // pieces of 0.5 m, the last (braking to rest) in 4 of 0.125 m.
  const std::vector<Eigen::Vector2d> expected = {
      {0.0, 0.0}, {0.1, 0.0},   {0.2, 0.0},  {0.3, 0.0},   {0.4, 0.0}, {0.8, 0.0},
      {1.2, 0.0}, {2.2, 0.0},   {2.2, 0.3},  {2.2, 1.3},   {2.2, 1.8}, {2.2, 2.3},
      {2.2, 2.8}, {2.2, 2.925}, {2.2, 3.05}, {2.2, 3.175}, {2.2, 3.3}};
  ASSERT_EQ(dense.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i)
    EXPECT_NEAR((dense[i] - expected[i]).norm(), 0.0, kRoundOff) << "point " << i;
  // No corner: every edge is cut all along, its first and last piece again.
  EXPECT_EQ(densifyWaypoints({{0.0, 0.0}, {1.2, 0.0}}, 0.5, 1.0).size(), 10u);
  // From a moving start the first piece stays whole (0.4 m, 0.8 m, then 0.9 ... 1.2 m).
  EXPECT_EQ(densifyWaypoints({{0.0, 0.0}, {1.2, 0.0}}, 0.5, 1.0, false).size(), 7u);
  // One piece from rest to the goal is cut once.
  EXPECT_EQ(densifyWaypoints({{0.0, 0.0}, {0.4, 0.0}}, 0.5, 1.0).size(), 5u);
  EXPECT_THROW(densifyWaypoints(dense, 0.0), std::invalid_argument);
  EXPECT_THROW(densifyWaypoints(dense, 0.5, -1.0), std::invalid_argument);
}

// A plan through intermediate goals (legs joined into one /plan) is one spline: it keeps cruising
// through a goal on a straight line and only slows down, without stopping, at a goal where the
// path turns.
TEST(TimeAllocation, PassesIntermediateGoalsWithoutStopping)
{
  const TrajectoryLimits limits;
  const Eigen::Vector2d straight_goal(4.0, 0.0), corner_goal(8.0, 0.0);
  const std::vector<Eigen::Vector2d> plan =
      densifyWaypoints({{0.0, 0.0}, straight_goal, corner_goal, {8.0, 4.0}}, kDefaultKnotSpacing);
  const SplineTrajectory trajectory = fitTimedTrajectory(plan, 0.0, limits);
  double straight_speed = -1.0, corner_speed = -1.0;
  for (std::size_t k = 0; k <= trajectory.segmentCount(); ++k)
  {
    const double speed = trajectory.evaluate(trajectory.knotTimes()[k]).linear_speed;
    if ((trajectory.waypoint(k) - straight_goal).norm() < kRoundOff)
      straight_speed = speed;
    if ((trajectory.waypoint(k) - corner_goal).norm() < kRoundOff)
      corner_speed = speed;
  }
  EXPECT_NEAR(straight_speed, limits.max_linear_speed, 0.01);
  EXPECT_GT(corner_speed, 0.2 * limits.max_linear_speed);
  EXPECT_LT(corner_speed, 0.9 * limits.max_linear_speed);
}

/// A plan from rest that starts next to an obstacle: a first edge of first_edge [m] out of the
/// inflation, a 90 degree turn, then 1.8 m; with halvings > 0 its second edge also holds the points
/// the corner check's splits leave on it (each split halves the edge towards the corner).
std::vector<Eigen::Vector2d> jambPlan(double first_edge, int halvings)
{
  const Eigen::Vector2d corner(first_edge, 0.0), along(0.0, 1.0);
  std::vector<Eigen::Vector2d> plan = {{0.0, 0.0}, corner};
  for (int k = halvings; k >= 1; --k)
    plan.push_back(corner + 1.8 / std::pow(2.0, k) * along);
  plan.push_back(corner + 1.8 * along);
  return densifyWaypoints(plan, kDefaultKnotSpacing);
}

// After a braking whose rest point lay in a door next to its jamb, the plan from rest there was
// timed at 242 to 4022 s for 1.5 to 2 m: the stretching around a sharp corner with knots close
// to it kept slowing a growing neighbourhood, and only the uniform scaling of the whole plan
// took it back (this plan with 6 splits: 169, 143 and 94 s for the three first edges, at 0.016 to
// 0.027 m/s peak). With the splits it takes at most twice the time of the same plan without
// them, comes within 80 % of the speed limit on its long edge and meets every limit exactly.
TEST(TimeAllocation, ASharpTurnNextToTheStartWithKnotsNearItIsNotCrawled)
{
  TrajectoryLimits limits;
  for (double first_edge : {0.001, 0.01, 0.05})
  {
    const SplineTrajectory unsplit = fitTimedTrajectory(jambPlan(first_edge, 0), 0.0, limits);
    for (int halvings : {3, 6})
    {
      const SplineTrajectory split =
          fitTimedTrajectory(jambPlan(first_edge, halvings), 0.0, limits);
      EXPECT_LE(split.duration(), 2.0 * unsplit.duration())
          << first_edge << " m first edge, " << halvings << " splits";
      const MotionPeaks peaks = trajectoryPeaks(split);
      EXPECT_LE(peaks.linear_speed, limits.max_linear_speed + kRoundOff);
      EXPECT_LE(peaks.angular_speed, limits.max_angular_speed + kRoundOff)
          << first_edge << " m first edge, " << halvings << " splits";
      EXPECT_LE(peaks.acceleration, limits.max_acceleration + kRoundOff);
      // The robot does not crawl: it cruises near the speed limit somewhere on the way.
      EXPECT_GT(peaks.linear_speed, 0.8 * limits.max_linear_speed)
          << first_edge << " m first edge, " << halvings << " splits, " << split.duration() << " s";
    }
  }
}

/// The plan of the replan tests: a turn left, then a sharper one, densified as the generator does.
std::vector<Eigen::Vector2d> replanPlan()
{
  return densifyWaypoints({{0.0, 0.0}, {3.0, 0.5}, {3.5, 3.0}}, kDefaultKnotSpacing,
                          kDefaultCornerLength, /*from_rest=*/false);
}

// A replan from a moving reference: the trajectory starts with the given velocity and still
// meets every limit exactly.
TEST(TimeAllocation, StartsWithTheGivenVelocityWithinTheLimits)
{
  const TrajectoryLimits limits;
  const std::vector<Eigen::Vector2d> plan = replanPlan();
  const Eigen::Vector2d start_velocity(0.45, 0.1);
  const SplineTrajectory trajectory = fitTimedTrajectory(plan, 0.0, limits, start_velocity);
  EXPECT_NEAR((trajectory.evaluate(0.0).velocity - start_velocity).norm(), 0.0, kRoundOff);
  const MotionPeaks peaks = trajectoryPeaks(trajectory);
  EXPECT_LE(peaks.linear_speed, limits.max_linear_speed + kRoundOff);
  EXPECT_LE(peaks.acceleration, limits.max_acceleration + kRoundOff);
  EXPECT_LE(peaks.angular_speed, limits.max_angular_speed + kRoundOff);
  EXPECT_THROW(fitTimedTrajectory(plan, 0.0, limits, {0.6, 0.0}), std::invalid_argument);
  EXPECT_THROW(fitTimedTrajectory(plan, 0.0, limits, {std::nan(""), 0.0}), std::invalid_argument);
}

// The hand-over with a matched acceleration: the new trajectory starts at the reference's
// position, velocity AND acceleration, passes the same waypoints at the same times, stays C2
// at every knot (the free one too) and within every limit; an acceleration it cannot meet
// within the limits is refused (empty), bad input by name.
TEST(TimeAllocation, MatchesTheStartAccelerationAtTheSameKnots)
{
  const TrajectoryLimits limits;
  const std::vector<Eigen::Vector2d> plan = replanPlan();
  const Eigen::Vector2d start_velocity(0.4, 0.1);
  const SplineTrajectory moving = fitTimedTrajectory(plan, 0.3, limits, start_velocity);
  // Not what the spline starts with by itself (0.11 m/s^2 apart, about what an old reference
  // accelerating along its own curve differs by).
  const Eigen::Vector2d start_acceleration =
      moving.evaluate(0.0).acceleration + Eigen::Vector2d(-0.08, 0.08);
  const StartAccelerationMatch match = matchStartAcceleration(moving, start_acceleration, limits);
  ASSERT_EQ(match.matched_share, 1.0);
  ASSERT_EQ(match.first_stretch, 1.0);  // the first candidate meets the limits
  const SplineTrajectory& matched = match.trajectory;
  const TrajectoryPoint start = matched.evaluate(0.0);
  EXPECT_NEAR((start.position - plan.front()).norm(), 0.0, kRoundOff);
  EXPECT_NEAR((start.velocity - start_velocity).norm(), 0.0, kRoundOff);
  EXPECT_NEAR((start.acceleration - start_acceleration).norm(), 0.0, kRoundOff);
  ASSERT_EQ(matched.segmentCount(), moving.segmentCount() + 1);
  for (std::size_t k = 1; k < plan.size(); ++k)
  {
    EXPECT_DOUBLE_EQ(matched.knotTimes()[k + 1], moving.knotTimes()[k]);
    EXPECT_NEAR((matched.waypoint(k + 1) - plan[k]).norm(), 0.0, kRoundOff) << "waypoint " << k;
  }
  for (std::size_t k = 1; k + 1 < matched.knotTimes().size(); ++k)  // C2 at each inner knot
  {
    const double h = matched.knotTimes()[k] - matched.knotTimes()[k - 1];
    for (const PiecewiseCubic* axis : {&matched.x(), &matched.y()})
    {
      EXPECT_NEAR(axis->segments()[k - 1].firstDerivative(h), axis->segments()[k].c, kRoundOff);
      EXPECT_NEAR(axis->segments()[k - 1].secondDerivative(h), 2.0 * axis->segments()[k].b,
                  kRoundOff);
    }
  }
  EXPECT_DOUBLE_EQ(matched.duration(), moving.duration());
  EXPECT_NEAR(matched.evaluate(matched.duration()).linear_speed, 0.0, kRoundOff);
  EXPECT_DOUBLE_EQ(matched.finalHeading(), 0.3);
  const MotionPeaks peaks = trajectoryPeaks(matched);
  EXPECT_LE(peaks.linear_speed, limits.max_linear_speed + kRoundOff);
  EXPECT_LE(peaks.acceleration, limits.max_acceleration + kRoundOff);
  EXPECT_LE(peaks.angular_speed, limits.max_angular_speed + kRoundOff);
  // The change stays near the start: by the last segments the curves agree.
  const double late = moving.knotTimes()[moving.segmentCount() - 2];
  EXPECT_LT((matched.evaluate(late).position - moving.evaluate(late).position).norm(), 1e-4);

  // An acceleration above the limit cannot be matched within it: the trajectory stays as it
  // was.
  const StartAccelerationMatch beyond = matchStartAcceleration(moving, {0.0, 0.8}, limits);
  EXPECT_LT(beyond.matched_share, 1.0);
  EXPECT_LE(trajectoryPeaks(beyond.trajectory).acceleration, limits.max_acceleration + kRoundOff);
  expectInvalidArgumentNaming(
      [&] {
        matchStartAcceleration(moving, {std::nan(""), 0.0}, limits);
      },
      "start_acceleration");
  expectInvalidArgumentNaming(
      [&] {
        matchStartAcceleration(SplineTrajectory(), {0.0, 0.0}, limits);
      },
      "empty");
}

/// Plans with the corners a PRM plan has: a right angle, a hairpin, a zigzag of short edges.
std::vector<std::vector<Eigen::Vector2d>> handoverPlans()
{
  return {{{0.0, 0.0}, {3.0, 0.5}, {3.5, 3.0}},
          {{0.0, 0.0}, {2.0, 0.0}, {2.0, 2.0}, {4.0, 2.0}},
          {{0.0, 0.0}, {2.5, 0.0}, {2.8, 0.6}, {0.5, 1.0}},
          {{0.0, 0.0}, {1.0, 0.4}, {1.6, -0.2}, {2.4, 0.5}, {3.0, -0.1}, {4.5, 0.3}},
          {{0.0, 0.0}, {4.0, 0.0}, {4.3, 0.05}, {6.0, 1.5}}};
}

// Hand-overs at every 0.1 s along trajectories from rest: the reference's state there starts
// a new trajectory through the rest of the plan's corners (those the reference has passed
// dropped, and one closer than the trajectory generator's kMinHandoverSpacing). Every one
// continues the reference in position and velocity, is C2 at every inner knot (the free one
// too), meets every limit exactly and reaches the goal; its acceleration steps by no more than
// the velocity-only trajectory's, and it matches the reference's acceleration exactly in at
// least kMinMatchedShare of them (599 of 685; with the one candidate of before, the free knot
// in the middle of the first segment as the time allocation timed it, 502: the rest round a
// corner at the acceleration limit towards a straight rest of the plan, or brake for the goal).
TEST(TimeAllocation, HandOversKeepPositionVelocityAndAccelerationWithinTheLimits)
{
  const TrajectoryLimits limits;
  int handovers = 0, matched = 0;
  for (const std::vector<Eigen::Vector2d>& plan : handoverPlans())
  {
    const std::vector<Eigen::Vector2d> dense = densifyWaypoints(plan, kDefaultKnotSpacing);
    const SplineTrajectory old = fitTimedTrajectory(dense, 0.0, limits);
    // The time the old trajectory passes each corner of the plan.
    std::vector<double> corner_times;
    for (const Eigen::Vector2d& corner : plan)
      corner_times.push_back(old.knotTimes()[static_cast<std::size_t>(
          std::find(dense.begin(), dense.end(), corner) - dense.begin())]);
    for (double t = 0.1; t < old.duration() - 0.5; t += 0.1)
    {
      const TrajectoryPoint reference = old.evaluate(t);
      std::vector<Eigen::Vector2d> rest = {reference.position};
      for (std::size_t k = 1; k < plan.size(); ++k)
        if (corner_times[k] > t && (plan[k] - reference.position).norm() >= 0.05)
          rest.push_back(plan[k]);
      if (rest.size() < 2 || (rest[1] - rest[0]).dot(reference.velocity) <= 0.0)
        continue;
      const SplineTrajectory moving =
          fitTimedTrajectory(densifyWaypoints(rest, kDefaultKnotSpacing, kDefaultCornerLength,
                                              /*from_rest=*/false),
                             0.0, limits, reference.velocity);
      if (moving.evaluate(0.0).linear_speed == 0.0)
        continue;  // the time allocation fell back to rest (a replan the generator brakes for)
      ++handovers;
      const StartAccelerationMatch match =
          matchStartAcceleration(moving, reference.acceleration, limits);
      const SplineTrajectory& started = match.trajectory;
      const TrajectoryPoint start = started.evaluate(0.0);
      EXPECT_NEAR((start.position - reference.position).norm(), 0.0, kRoundOff) << "t " << t;
      EXPECT_NEAR((start.velocity - reference.velocity).norm(), 0.0, kRoundOff) << "t " << t;
      // The acceleration: matched exactly, or at least stepping by no more than without the
      // match.
      const double step = (start.acceleration - reference.acceleration).norm();
      if (match.matched_share == 1.0)
      {
        ++matched;
        EXPECT_NEAR(step, 0.0, 1e-6) << "t " << t;
      }
      EXPECT_LE(step, (moving.evaluate(0.0).acceleration - reference.acceleration).norm() + 1e-9)
          << "t " << t;
      for (std::size_t k = 1; k + 1 < started.knotTimes().size(); ++k)
      {
        const double h = started.knotTimes()[k] - started.knotTimes()[k - 1];
        for (const PiecewiseCubic* axis : {&started.x(), &started.y()})
        {
          EXPECT_NEAR(axis->segments()[k - 1].firstDerivative(h), axis->segments()[k].c, 1e-6);
          EXPECT_NEAR(axis->segments()[k - 1].secondDerivative(h), 2.0 * axis->segments()[k].b,
                      1e-6);
        }
      }
      const MotionPeaks peaks = trajectoryPeaks(started);
      EXPECT_LE(peaks.linear_speed, limits.max_linear_speed + kRoundOff) << "t " << t;
      EXPECT_LE(peaks.acceleration, limits.max_acceleration + kRoundOff) << "t " << t;
      EXPECT_LE(peaks.angular_speed, limits.max_angular_speed + kRoundOff) << "t " << t;
      // The goal is still reached, at rest.
      EXPECT_NEAR((started.evaluate(started.duration()).position - plan.back()).norm(), 0.0,
                  kRoundOff);
    }
  }
  ASSERT_GT(handovers, 600);
  EXPECT_GE(matched, kMinMatchedShare * handovers) << matched << " of " << handovers;
}

class RandomPaths : public testing::TestWithParam<unsigned>
{
};

TEST_P(RandomPaths, NeverExceedTheLimitsWhenSampledEveryMillisecond)
{
  const std::vector<Eigen::Vector2d> waypoints = randomWalk(GetParam(), 25);
  TrajectoryLimits limits;
  limits.max_linear_speed = 0.5;
  limits.max_angular_speed = 2.0;
  limits.max_acceleration = 0.5;
  const SplineTrajectory trajectory = fitTimedTrajectory(waypoints, 0.0, limits);
  for (std::size_t i = 0; i < waypoints.size(); ++i)
    EXPECT_NEAR((trajectory.waypoint(i) - waypoints[i]).norm(), 0.0, kRoundOff);
  double peak_speed = 0.0, peak_acceleration = 0.0, peak_yaw_rate = 0.0;
  for (double t = 0.0; t <= trajectory.duration(); t += kCheckStep)
  {
    const TrajectoryPoint point = trajectory.evaluate(t);
    peak_speed = std::max(peak_speed, point.linear_speed);
    peak_acceleration = std::max(peak_acceleration, point.acceleration.norm());
    peak_yaw_rate = std::max(peak_yaw_rate, std::abs(point.angular_speed));
  }
  EXPECT_LE(peak_speed, limits.max_linear_speed + kRoundOff);
  EXPECT_LE(peak_acceleration, limits.max_acceleration + kRoundOff);
  EXPECT_LE(peak_yaw_rate, limits.max_angular_speed + kRoundOff);
}

TEST_P(RandomPaths, TotalTimeIsAtLeastTheLengthOverTheSpeedLimit)
{
  const std::vector<Eigen::Vector2d> waypoints = randomWalk(GetParam(), 25);
  const TrajectoryLimits limits;
  double length = 0.0;
  for (std::size_t i = 1; i < waypoints.size(); ++i)
    length += (waypoints[i] - waypoints[i - 1]).norm();
  const SplineTrajectory trajectory = fitTimedTrajectory(waypoints, 0.0, limits);
  EXPECT_GE(trajectory.duration(), length / limits.max_linear_speed);
  // Some limit is active somewhere: the allocation does not waste time everywhere.
  const MotionPeaks peaks = trajectoryPeaks(trajectory);
  const double worst = std::max({peaks.linear_speed / limits.max_linear_speed,
                                 peaks.angular_speed / limits.max_angular_speed,
                                 std::sqrt(peaks.acceleration / limits.max_acceleration)});
  EXPECT_GT(worst, 1.0 / (1.0 + kStretchTolerance));
}

// The baseline: times proportional to the segment lengths, slowed down uniformly until every
// limit holds. The allocation may not be slower.
TEST_P(RandomPaths, IsNeverSlowerThanUniformScaling)
{
  const std::vector<Eigen::Vector2d> waypoints = randomWalk(GetParam(), 25);
  const TrajectoryLimits limits;
  std::vector<double> knots = {0.0};
  for (std::size_t i = 1; i < waypoints.size(); ++i)
    knots.push_back(knots.back() +
                    (waypoints[i] - waypoints[i - 1]).norm() / limits.max_linear_speed);
  const SplineTrajectory unscaled = fitRestToRestTrajectory(knots, waypoints, 0.0);
  const double uniform =
      unscaled.duration() * std::max(1.0, requiredStretch(trajectoryPeaks(unscaled), limits));
  EXPECT_LE(fitTimedTrajectory(waypoints, 0.0, limits).duration(), uniform * (1.0 + kRoundOff));
}

// Long walks: the stretching is local (windows around the offending segments) and its cheap
// bounds decide most segments without a root search; the result must still meet every limit
// exactly (the exact peaks, not samples), and a few hard corners must not slow the whole
// trajectory down (before, a segment the 20 stretching rounds left unresolved scaled every
// segment: 1000 waypoints took 2 x the time per metre of 100).
TEST_P(RandomPaths, LongWalksMeetTheLimitsExactlyAndAreNotSlowedDownAsAWhole)
{
  const std::vector<Eigen::Vector2d> waypoints = randomWalk(GetParam(), 1500);
  const std::vector<Eigen::Vector2d> start(waypoints.begin(), waypoints.begin() + 100);
  const TrajectoryLimits limits;
  auto length = [](const std::vector<Eigen::Vector2d>& path)
  {
    double total = 0.0;
    for (std::size_t i = 1; i < path.size(); ++i)
      total += (path[i] - path[i - 1]).norm();
    return total;
  };
  const SplineTrajectory trajectory = fitTimedTrajectory(waypoints, 0.0, limits);
  const MotionPeaks peaks = trajectoryPeaks(trajectory);
  EXPECT_LE(peaks.linear_speed, limits.max_linear_speed + kRoundOff);
  EXPECT_LE(peaks.acceleration, limits.max_acceleration + kRoundOff);
  EXPECT_LE(peaks.angular_speed, limits.max_angular_speed + kRoundOff);
  EXPECT_GT(peaks.linear_speed, 0.99 * limits.max_linear_speed);
  const double per_metre = trajectory.duration() / length(waypoints);
  const double short_per_metre = fitTimedTrajectory(start, 0.0, limits).duration() / length(start);
  EXPECT_LT(per_metre, 2.0 * short_per_metre);
}

INSTANTIATE_TEST_SUITE_P(FixedSeeds, RandomPaths, testing::Values(1u, 2u, 3u, 4u, 5u, 6u, 7u, 8u));

}  // namespace
}  // namespace diff_drive_nav
