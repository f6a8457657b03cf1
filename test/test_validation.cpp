// The validation helpers (core/validation.h): each rule accepts its edge and rejects just past
// it and any non-finite number, with the one wording "<name> = <value>: must be <rule>" (the
// whole message is the needle).
#include <gtest/gtest.h>

#include "expect_rejected.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "diff_drive_nav/core/motion_controller.h"
#include "diff_drive_nav/core/validation.h"

namespace diff_drive_nav
{
namespace
{
const double kNan = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

TEST(Validation, NumbersArePrintedWithoutTrailingZeros)
{
  EXPECT_EQ(formatNumber(0.0), "0");
  EXPECT_EQ(formatNumber(2.0), "2");
  EXPECT_EQ(formatNumber(0.5), "0.5");
  EXPECT_EQ(formatNumber(-1.25), "-1.25");
  EXPECT_EQ(formatNumber(200.0), "200");
  EXPECT_EQ(formatNumber(1e-6), "1e-06");
}

TEST(Validation, PositiveRejectsZeroNegativeAndNonFinite)
{
  EXPECT_NO_THROW(requirePositive("rate", 1e-9));
  expectInvalidArgumentNaming([] { requirePositive("rate", 0.0); }, "rate = 0: must be > 0");
  expectInvalidArgumentNaming([] { requirePositive("rate", -2.5); }, "rate = -2.5: must be > 0");
  expectInvalidArgumentNaming([] { requirePositive("rate", kNan); }, "rate = nan: must be > 0");
  expectInvalidArgumentNaming([] { requirePositive("rate", kInf); }, "rate = inf: must be > 0");
}

TEST(Validation, NonNegativeAcceptsZero)
{
  EXPECT_NO_THROW(requireNonNegative("latency", 0.0));
  expectInvalidArgumentNaming([] { requireNonNegative("latency", -0.1); },
                              "latency = -0.1: must be >= 0");
  expectInvalidArgumentNaming([] { requireNonNegative("latency", kNan); },
                              "latency = nan: must be >= 0");
}

TEST(Validation, AtLeastAndAtMostNameTheirBound)
{
  EXPECT_NO_THROW(requireAtLeast("trail_max_poses", 2, 2));
  expectInvalidArgumentNaming([] { requireAtLeast("trail_max_poses", 1, 2); },
                              "trail_max_poses = 1: must be >= 2");
  expectInvalidArgumentNaming(
      [] { requireAtLeast("robot_radius", 0.1, 0.15, "wheel_separation / 2"); },
      "robot_radius = 0.1: must be >= wheel_separation / 2 = 0.15");
  EXPECT_NO_THROW(requireAtMost("laser_rate", 200, 200, "physics_rate"));
  expectInvalidArgumentNaming([] { requireAtMost("laser_rate", 250, 200, "physics_rate"); },
                              "laser_rate = 250: must be <= physics_rate = 200");
  expectInvalidArgumentNaming([] { requireAtMost("laser_rate", kInf, 200); },
                              "laser_rate = inf: must be <= 200");
}

TEST(Validation, AboveAndBelowRejectTheirBoundItself)
{
  EXPECT_NO_THROW(requireBelow("k_beta", -1e-9, 0.0));
  expectInvalidArgumentNaming([] { requireBelow("k_beta", 0.0, 0.0); }, "k_beta = 0: must be < 0");
  expectInvalidArgumentNaming([] { requireBelow("k_beta", kNan, 0.0); },
                              "k_beta = nan: must be < 0");
  expectInvalidArgumentNaming([] { requireBelow("free_thresh", 0.7, 0.65, "occupied_thresh"); },
                              "free_thresh = 0.7: must be < occupied_thresh = 0.65");
  EXPECT_NO_THROW(requireAbove("k_alpha", 3.0, 1.0, "k_rho"));
  expectInvalidArgumentNaming([] { requireAbove("k_alpha", 1.0, 1.0, "k_rho"); },
                              "k_alpha = 1: must be > k_rho = 1");
  expectInvalidArgumentNaming([] { requireAbove("k_alpha", kInf, 1.0); },
                              "k_alpha = inf: must be > 1");
}

TEST(Validation, PosesMustBeFiniteInEveryCoordinate)
{
  EXPECT_NO_THROW(requireFinite("x, y, theta", Pose2D{1.0, -2.0, 0.5}));
  expectInvalidArgumentNaming(
      [] {
        requireFinite("x, y, theta", Pose2D{1.0, kNan, 0.0});
      },
      "x, y, theta = (1, nan, 0): must be finite");
  expectInvalidArgumentNaming(
      [] {
        requireFinite("origin", Pose2D{0.0, 0.0, kInf});
      },
      "origin = (0, 0, inf): must be finite");
}

TEST(Validation, DifferentStringsNameBothParameters)
{
  EXPECT_NO_THROW(requireDifferent("odom_frame", "odom", "map_frame", "map"));
  expectInvalidArgumentNaming([] { requireDifferent("odom_frame", "map", "map_frame", "map"); },
                              "odom_frame = 'map': must differ from map_frame");
}

TEST(Validation, RangesShowWhichBoundsBelongToThem)
{
  EXPECT_NO_THROW(requireInRange("alpha", 0.0, 0.0, 1.0));
  EXPECT_NO_THROW(requireInRange("alpha", 1.0, 0.0, 1.0));
  expectInvalidArgumentNaming([] { requireInRange("alpha", 1.5, 0.0, 1.0); },
                              "alpha = 1.5: must be in [0, 1]");
  expectInvalidArgumentNaming([] { requireInRange("alpha", kNan, 0.0, 1.0); },
                              "alpha = nan: must be in [0, 1]");
  expectInvalidArgumentNaming(
      [] { requireInRange("error", 0.5, -0.5, 0.5, Bound::kOpen, Bound::kOpen); },
      "error = 0.5: must be in (-0.5, 0.5)");
  expectInvalidArgumentNaming(
      [] { requireInRange("quality", 0.0, 0.0, 1.0, Bound::kOpen, Bound::kClosed); },
      "quality = 0: must be in (0, 1]");
  EXPECT_NO_THROW(requireInRange("quality", 1.0, 0.0, 1.0, Bound::kOpen, Bound::kClosed));
  expectInvalidArgumentNaming(
      [] { requireInRange("hysteresis", 1.0, 0.0, 1.0, Bound::kClosed, Bound::kOpen); },
      "hysteresis = 1: must be in [0, 1)");
}

TEST(Validation, EmptyStringsNameWhatIsMissing)
{
  EXPECT_NO_THROW(requireNonEmpty("map_frame", "map", "a frame"));
  expectInvalidArgumentNaming([] { requireNonEmpty("map_frame", "", "a frame"); },
                              "map_frame is empty: must name a frame");
}

TEST(Validation, ChoicesAreParsedByNameAndListedWhenUnknown)
{
  EXPECT_EQ(parseControlMode("lyapunov"), ControlMode::kLyapunov);
  EXPECT_EQ(parseControlMode("point_to_point"), ControlMode::kPointToPoint);
  expectInvalidArgumentNaming(
      [] { parseControlMode("pure_pursuit"); },
      "mode = 'pure_pursuit': must be one of tracking, point_to_point, lyapunov");
}

}  // namespace
}  // namespace diff_drive_nav
