#include <gtest/gtest.h>

#include <cmath>

#include "diff_drive_nav/core/angles.h"

namespace diff_drive_nav
{
namespace
{
constexpr double kTolerance = 1e-12;

TEST(WrapAngle, KeepsAnglesInsideTheInterval)
{
  EXPECT_NEAR(wrapAngle(0.0), 0.0, kTolerance);
  EXPECT_NEAR(wrapAngle(1.0), 1.0, kTolerance);
  EXPECT_NEAR(wrapAngle(-3.0), -3.0, kTolerance);
}

TEST(WrapAngle, MapsMinusPiToPlusPi)
{
  // The interval is (-pi, pi]: both ends of a half turn land on +pi.
  EXPECT_NEAR(wrapAngle(M_PI), M_PI, kTolerance);
  EXPECT_NEAR(wrapAngle(-M_PI), M_PI, kTolerance);
  EXPECT_NEAR(wrapAngle(3.0 * M_PI), M_PI, 1e-9);
}

TEST(WrapAngle, FoldsWholeTurns)
{
  EXPECT_NEAR(wrapAngle(2.0 * M_PI + 0.5), 0.5, 1e-12);
  EXPECT_NEAR(wrapAngle(-2.0 * M_PI - 0.5), -0.5, 1e-12);
  EXPECT_NEAR(wrapAngle(100.0 * M_PI + 0.25), 0.25, 1e-9);
  EXPECT_NEAR(wrapAngle(1.5 * M_PI), -0.5 * M_PI, 1e-12);
}

TEST(WrapAngle, ResultIsAlwaysInHalfOpenInterval)
{
  for (double angle = -50.0; angle <= 50.0; angle += 0.01)
  {
    const double wrapped = wrapAngle(angle);
    EXPECT_GT(wrapped, -M_PI);
    EXPECT_LE(wrapped, M_PI);
    EXPECT_NEAR(std::cos(wrapped), std::cos(angle), 1e-9);
    EXPECT_NEAR(std::sin(wrapped), std::sin(angle), 1e-9);
  }
}

TEST(AngleDifference, TakesTheShortWayAcrossPi)
{
  EXPECT_NEAR(angleDifference(M_PI - 0.1, -M_PI + 0.1), -0.2, 1e-12);
  EXPECT_NEAR(angleDifference(-M_PI + 0.1, M_PI - 0.1), 0.2, 1e-12);
}

}  // namespace
}  // namespace diff_drive_nav
