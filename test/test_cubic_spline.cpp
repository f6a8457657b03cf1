#include <gtest/gtest.h>

#include "expect_rejected.h"

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "diff_drive_nav/core/cubic_spline.h"

namespace diff_drive_nav
{
namespace
{
/// Round-off of a few operations on values of order 1.
constexpr double kExactTolerance = 1e-12;
/// What is asked of the continuity at the knots.
constexpr double kContinuityTolerance = 1e-9;

void expectSegment(const CubicSegment& segment, double a, double b, double c, double d)
{
  EXPECT_NEAR(segment.a, a, kExactTolerance);
  EXPECT_NEAR(segment.b, b, kExactTolerance);
  EXPECT_NEAR(segment.c, c, kExactTolerance);
  EXPECT_NEAR(segment.d, d, kExactTolerance);
}

// Solved by hand: by symmetry the middle slope is 0, so each half is the Hermite cubic from
// rest to rest, 3 s^2 - 2 s^3 up and 1 - 3 s^2 + 2 s^3 down.
TEST(CubicSpline, SymmetricTwoSegmentExampleSolvedByHand)
{
  const PiecewiseCubic spline = fitClampedCubicSpline({0.0, 1.0, 2.0}, {0.0, 1.0, 0.0});
  ASSERT_EQ(spline.segmentCount(), 2u);
  expectSegment(spline.segments()[0], -2.0, 3.0, 0.0, 0.0);
  expectSegment(spline.segments()[1], 2.0, -3.0, 0.0, 1.0);
}

// Solved by hand: t = (0, 1, 3), x = (0, 2, 2), at rest at both ends. The C2 row at t_1 is
// m_0 / 1 + 2 (1 + 1/2) m_1 + m_2 / 2 = 3 (2 / 1 + 0 / 2), so m_1 = 2; then
// segment 0 = -2 s^3 + 4 s^2, segment 1 = 0.5 s^3 - 2 s^2 + 2 s + 2.
TEST(CubicSpline, UnevenTwoSegmentExampleSolvedByHand)
{
  const PiecewiseCubic spline = fitClampedCubicSpline({0.0, 1.0, 3.0}, {0.0, 2.0, 2.0});
  ASSERT_EQ(spline.segmentCount(), 2u);
  expectSegment(spline.segments()[0], -2.0, 4.0, 0.0, 0.0);
  expectSegment(spline.segments()[1], 0.5, -2.0, 2.0, 2.0);
}

// The note's n = 2 example as written (SPEC §3 with its fix): eight equations in the eight
// global-time coefficients, solved densely, against the tridiagonal solver.
TEST(CubicSpline, MatchesTheSeedsEightEquationSystem)
{
  const double t0 = 0.5, t1 = 1.7, t2 = 2.4;
  const double x0 = 1.0, x1 = -0.4, x2 = 0.8, v0 = 0.3, v2 = -0.6;
  auto row = [](double t, int derivative)
  {
    Eigen::RowVector4d r;  // d^k/dt^k of (t^3, t^2, t, 1)
    if (derivative == 0)
      r << t * t * t, t * t, t, 1.0;
    else if (derivative == 1)
      r << 3.0 * t * t, 2.0 * t, 1.0, 0.0;
    else
      r << 6.0 * t, 2.0, 0.0, 0.0;
    return r;
  };
  Eigen::Matrix<double, 8, 8> system = Eigen::Matrix<double, 8, 8>::Zero();
  Eigen::Matrix<double, 8, 1> rhs = Eigen::Matrix<double, 8, 1>::Zero();
  system.block<1, 4>(0, 0) = row(t0, 0), rhs[0] = x0;  // P_01(t0) = x0
  system.block<1, 4>(1, 0) = row(t1, 0), rhs[1] = x1;  // P_01(t1) = x1
  system.block<1, 4>(2, 4) = row(t1, 0), rhs[2] = x1;  // P_12(t1) = x1
  system.block<1, 4>(3, 4) = row(t2, 0), rhs[3] = x2;  // P_12(t2) = x2 (fix)
  system.block<1, 4>(4, 0) = row(t1, 1), system.block<1, 4>(4, 4) = -row(t1, 1);  // C1 at t1
  system.block<1, 4>(5, 0) = row(t1, 2), system.block<1, 4>(5, 4) = -row(t1, 2);  // C2 at t1
  system.block<1, 4>(6, 0) = row(t0, 1), rhs[6] = v0;                             // P_01'(t0) = v0
  system.block<1, 4>(7, 4) = row(t2, 1), rhs[7] = v2;  // P_12'(t2) = v2 (fix)
  const Eigen::Matrix<double, 8, 1> coefficients = system.fullPivLu().solve(rhs);

  const PiecewiseCubic spline = fitClampedCubicSpline({t0, t1, t2}, {x0, x1, x2}, v0, v2);
  for (double t = t0; t <= t2; t += 0.01)
  {
    const int offset = t < t1 ? 0 : 4;
    const Eigen::Vector4d segment = coefficients.segment<4>(offset);
    const CubicSample sample = spline.evaluate(t);
    EXPECT_NEAR(sample.value, row(t, 0) * segment, kExactTolerance) << "t = " << t;
    EXPECT_NEAR(sample.first, row(t, 1) * segment, kExactTolerance) << "t = " << t;
    EXPECT_NEAR(sample.second, row(t, 2) * segment, kExactTolerance) << "t = " << t;
  }
}

// A cubic satisfies every condition of the clamped spline through its own samples, so the
// unique solution is the cubic itself.
TEST(CubicSpline, ReproducesAKnownCubicExactly)
{
  auto cubic = [](double t) { return ((0.3 * t - 1.0) * t + 2.0) * t - 1.0; };
  auto slope = [](double t) { return (0.9 * t - 2.0) * t + 2.0; };
  auto curvature = [](double t) { return 1.8 * t - 2.0; };
  const std::vector<double> knots = {0.0, 0.7, 1.5, 2.2, 4.0};
  std::vector<double> values;
  for (double t : knots)
    values.push_back(cubic(t));
  const PiecewiseCubic spline = fitClampedCubicSpline(knots, values, slope(0.0), slope(4.0));
  for (double t = 0.0; t <= 4.0; t += 0.05)
  {
    const CubicSample sample = spline.evaluate(t);
    EXPECT_NEAR(sample.value, cubic(t), kExactTolerance) << "t = " << t;
    EXPECT_NEAR(sample.first, slope(t), kExactTolerance) << "t = " << t;
    EXPECT_NEAR(sample.second, curvature(t), kExactTolerance) << "t = " << t;
    EXPECT_NEAR(sample.third, 1.8, kExactTolerance) << "t = " << t;
  }
}

TEST(CubicSpline, ContinuousUpToTheSecondDerivativeAtEveryKnot)
{
  std::mt19937 random(42);
  std::uniform_real_distribution<double> step(0.05, 3.0), value(-10.0, 10.0);
  std::vector<double> knots = {0.0}, values = {value(random)};
  for (int i = 0; i < 200; ++i)
  {
    knots.push_back(knots.back() + step(random));
    values.push_back(value(random));
  }
  const PiecewiseCubic spline = fitClampedCubicSpline(knots, values, 1.5, -2.5);
  const auto& segments = spline.segments();
  for (std::size_t i = 0; i + 1 < segments.size(); ++i)
  {
    const double h = knots[i + 1] - knots[i];
    EXPECT_NEAR(segments[i].value(h), values[i + 1], kContinuityTolerance) << "knot " << i + 1;
    EXPECT_NEAR(segments[i + 1].value(0.0), values[i + 1], kContinuityTolerance);
    EXPECT_NEAR(segments[i].firstDerivative(h), segments[i + 1].firstDerivative(0.0),
                kContinuityTolerance)
        << "knot " << i + 1;
    EXPECT_NEAR(segments[i].secondDerivative(h), segments[i + 1].secondDerivative(0.0),
                kContinuityTolerance)
        << "knot " << i + 1;
  }
}

TEST(CubicSpline, EndSlopesAreThePrescribedOnes)
{
  const PiecewiseCubic spline =
      fitClampedCubicSpline({0.0, 1.0, 2.5, 3.0}, {0.0, 1.0, -1.0, 2.0}, 0.75, -1.25);
  EXPECT_NEAR(spline.evaluate(0.0).first, 0.75, kExactTolerance);
  EXPECT_NEAR(spline.evaluate(3.0).first, -1.25, kExactTolerance);
  EXPECT_NEAR(spline.evaluate(0.0).value, 0.0, kExactTolerance);
  EXPECT_NEAR(spline.evaluate(3.0).value, 2.0, kExactTolerance);
}

TEST(CubicSpline, OneSegmentIsTheHermiteCubic)
{
  const PiecewiseCubic spline = fitClampedCubicSpline({0.0, 2.0}, {1.0, 3.0}, 0.0, 0.0);
  ASSERT_EQ(spline.segmentCount(), 1u);
  // From rest to rest over h = 2: 1 + 2 (3 (s/2)^2 - 2 (s/2)^3).
  expectSegment(spline.segments()[0], -0.5, 1.5, 0.0, 1.0);
}

TEST(PiecewiseCubic, FindsTheSegmentByBinarySearch)
{
  const PiecewiseCubic spline = fitClampedCubicSpline({0.0, 1.0, 2.0, 4.0}, {0.0, 1.0, 0.0, 1.0});
  EXPECT_EQ(spline.segmentIndex(-1.0), 0u);
  EXPECT_EQ(spline.segmentIndex(0.5), 0u);
  EXPECT_EQ(spline.segmentIndex(1.0), 1u);
  EXPECT_EQ(spline.segmentIndex(3.9), 2u);
  EXPECT_EQ(spline.segmentIndex(4.0), 2u);
  EXPECT_EQ(spline.segmentIndex(9.0), 2u);
}

TEST(PiecewiseCubic, IsAtRestOutsideItsKnots)
{
  const PiecewiseCubic spline = fitClampedCubicSpline({1.0, 2.0, 3.0}, {5.0, 6.0, 8.0}, 1.0, 1.0);
  const CubicSample before = spline.evaluate(0.0);
  EXPECT_NEAR(before.value, 5.0, kExactTolerance);
  EXPECT_NEAR(before.first, 0.0, kExactTolerance);
  EXPECT_NEAR(before.second, 0.0, kExactTolerance);
  const CubicSample after = spline.evaluate(7.0);
  EXPECT_NEAR(after.value, 8.0, kExactTolerance);
  EXPECT_NEAR(after.first, 0.0, kExactTolerance);
  EXPECT_NEAR(after.third, 0.0, kExactTolerance);
}

TEST(CubicSpline, RejectsBadInputWithAMessage)
{
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(fitClampedCubicSpline({0.0}, {1.0}), std::invalid_argument);
  EXPECT_THROW(fitClampedCubicSpline({0.0, 1.0}, {1.0}), std::invalid_argument);
  EXPECT_THROW(fitClampedCubicSpline({0.0, 1.0, 1.0}, {1.0, 2.0, 3.0}), std::invalid_argument);
  EXPECT_THROW(fitClampedCubicSpline({0.0, 2.0, 1.0}, {1.0, 2.0, 3.0}), std::invalid_argument);
  EXPECT_THROW(fitClampedCubicSpline({0.0, nan}, {1.0, 2.0}), std::invalid_argument);
  EXPECT_THROW(fitClampedCubicSpline({0.0, 1.0}, {nan, 2.0}), std::invalid_argument);
  EXPECT_THROW(fitClampedCubicSpline({0.0, 1.0}, {1.0, 2.0}, nan), std::invalid_argument);
  const auto repeated_knot_time = [] { fitClampedCubicSpline({0.0, 1.0, 1.0}, {1.0, 2.0, 3.0}); };
  expectInvalidArgumentNaming(repeated_knot_time, "increase");
}

TEST(PiecewiseCubic, RejectsMismatchedSizes)
{
  EXPECT_THROW(PiecewiseCubic({0.0, 1.0, 2.0}, {CubicSegment()}), std::invalid_argument);
  EXPECT_NO_THROW(PiecewiseCubic({}, {}));
  EXPECT_TRUE(PiecewiseCubic().empty());
}

}  // namespace
}  // namespace diff_drive_nav
