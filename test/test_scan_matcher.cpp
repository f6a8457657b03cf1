#include <gtest/gtest.h>

#include "expect_rejected.h"

#include <Eigen/Dense>

#include <cmath>
#include <limits>
#include <vector>

#include "diff_drive_nav/core/angles.h"
#include "diff_drive_nav/core/distance_field.h"
#include "diff_drive_nav/core/scan_matcher.h"
#include "localization_world.h"

namespace diff_drive_nav
{
namespace
{
using test_world::kResolution;

/// What the matcher must reach from a seed inside its window (required: localisation RMS < 2 cm,
/// heading < 1 deg): 1 cm and 0.3 deg on a clean synthetic scan.
constexpr double kPositionTolerance = 0.01;
constexpr double kHeadingTolerance = 0.3 * M_PI / 180.0;

ScanMatcher matcherFor(const OccupancyGrid& grid)
{
  ScanMatcher matcher{ScanMatcherParams()};
  matcher.setField(DistanceField(grid, 65, 0.5));
  return matcher;
}

void expectNear(const Pose2D& expected, const Pose2D& actual, const std::string& what)
{
  EXPECT_NEAR(actual.x, expected.x, kPositionTolerance) << what;
  EXPECT_NEAR(actual.y, expected.y, kPositionTolerance) << what;
  EXPECT_NEAR(angleDifference(actual.theta, expected.theta), 0.0, kHeadingTolerance) << what;
}

TEST(DistanceField, ZeroOnTheWallFaceSignedAroundIt)
{
  // Wall cells from x = 2.5 m on: their face is at x = 2.5 m.
  OccupancyGrid grid(80, 40, kResolution, Pose2D{0.0, 0.0, 0.0});
  test_world::fillBox(grid, 2.5, 0.0, 4.0, 2.0);
  const DistanceField field(grid, 65, 0.5);
  EXPECT_FALSE(field.empty());
  double gx = 0.0, gy = 0.0;
  EXPECT_NEAR(field.evaluate(2.5, 1.0, gx, gy), 0.0, 1e-6);
  EXPECT_NEAR(gx, -1.0, 1e-6);  // the distance grows away from the wall, towards -x
  EXPECT_NEAR(gy, 0.0, 1e-6);
  EXPECT_NEAR(field.value(2.1, 1.0), 0.4, 1e-6);   // 0.4 m in front of the face
  EXPECT_NEAR(field.value(2.6, 1.0), -0.1, 1e-6);  // 0.1 m inside the wall
  EXPECT_NEAR(field.value(0.5, 1.0), 0.5, 1e-6);   // clamped at max_distance
  EXPECT_NEAR(field.value(-5.0, 1.0), 0.5, 1e-6);  // off the grid
  EXPECT_TRUE(DistanceField(OccupancyGrid(10, 10, 0.05, Pose2D{}), 65, 0.5).empty());
  EXPECT_TRUE(DistanceField(OccupancyGrid(), 65, 0.5).empty());
}

TEST(ScanMatcher, RefineRecoversSmallOffsetsToSubCellAccuracy)
{
  const OccupancyGrid grid = test_world::world();
  const ScanMatcher matcher = matcherFor(grid);
  const Pose2D truth{3.0, 2.0, 0.4};
  const ScanPoints scan = test_world::scanAt(grid, truth);
  for (const Pose2D& offset :
       {Pose2D{0.05, -0.04, 0.03}, Pose2D{-0.06, 0.02, -0.05}, Pose2D{0.0, 0.07, 0.0}})
  {
    const Pose2D seed{truth.x + offset.x, truth.y + offset.y, truth.theta + offset.theta};
    const MatchResult result = matcher.refine(scan, seed);
    ASSERT_TRUE(result.valid) << result.error;
    expectNear(truth, result.pose, "refine");
    EXPECT_GT(result.quality, 0.95);
    EXPECT_LT(result.rms_residual, 0.02);
  }
}

TEST(ScanMatcher, SearchRecoversThirtyCentimetresAndFifteenDegrees)
{
  const OccupancyGrid grid = test_world::world();
  const ScanMatcher matcher = matcherFor(grid);
  const double deg15 = 15.0 * M_PI / 180.0;
  const std::vector<Pose2D> truths{
      {3.0, 2.0, 0.4}, {6.0, 3.5, -2.0}, {1.5, 6.5, 3.0}, {8.5, 6.5, 1.2}};
  const std::vector<Pose2D> offsets{
      {0.3, 0.0, deg15}, {-0.21, 0.21, -deg15}, {0.0, -0.3, deg15}, {-0.3, 0.0, -deg15}};
  for (std::size_t i = 0; i < truths.size(); ++i)
  {
    const Pose2D& truth = truths[i];
    const ScanPoints scan = test_world::scanAt(grid, truth, static_cast<unsigned>(i + 1));
    for (const Pose2D& offset : offsets)
    {
      const Pose2D seed{truth.x + offset.x, truth.y + offset.y, truth.theta + offset.theta};
      const MatchResult result = matcher.search(scan, seed);
      ASSERT_TRUE(result.valid) << result.error;
      expectNear(truth, result.pose, "truth " + std::to_string(i));
      EXPECT_GT(result.quality, 0.95);
      EXPECT_GT(result.search_score, 0.5);
    }
  }
}

TEST(ScanMatcher, QualityHighAtTheTruthLowFarFromIt)
{
  const OccupancyGrid grid = test_world::world();
  const ScanMatcher matcher = matcherFor(grid);
  const Pose2D truth{6.0, 3.5, -2.0};
  const ScanPoints scan = test_world::scanAt(grid, truth);
  EXPECT_GT(matcher.quality(scan, truth), 0.95);
  EXPECT_LT(matcher.quality(scan, Pose2D{truth.x + 1.0, truth.y - 0.7, truth.theta + 0.8}), 0.5);
  // A refine far from the truth converges somewhere, but says it is a bad match.
  const MatchResult bad = matcher.refine(scan, Pose2D{2.0, 6.0, 1.0});
  EXPECT_LT(bad.quality, 0.5);
}

TEST(ScanMatcher, CovarianceIsLargeAlongACorridorAndSmallAcrossIt)
{
  // A corridor 1 m wide and 30 m long: the laser (6 m) sees no end, so x is unconstrained.
  OccupancyGrid grid(600, 40, kResolution, Pose2D{0.0, 0.0, 0.0});
  test_world::fillBox(grid, 0.0, 0.0, 30.0, 0.45);
  test_world::fillBox(grid, 0.0, 1.55, 30.0, 2.0);
  const ScanMatcher matcher = matcherFor(grid);
  const Pose2D truth{15.0, 1.0, 0.1};
  const MatchResult result =
      matcher.refine(test_world::scanAt(grid, truth), Pose2D{15.03, 1.03, 0.12});
  ASSERT_TRUE(result.valid) << result.error;
  EXPECT_NEAR(result.pose.y, truth.y, kPositionTolerance);
  EXPECT_NEAR(result.pose.theta, truth.theta, kHeadingTolerance);
  // x stays at the seed (the prior): nothing in the scan moves it.
  EXPECT_NEAR(result.pose.x, 15.03, 0.005);
  const Eigen::Matrix3d& c = result.covariance;
  EXPECT_GT(c(0, 0), 100.0 * c(1, 1));
  EXPECT_GT(std::sqrt(c(0, 0)), 0.05);  // about the prior's 0.1 m
  EXPECT_LT(std::sqrt(c(1, 1)), 0.005);
  EXPECT_GT(c.determinant(), 0.0);
  EXPECT_NEAR(c(0, 1), c(1, 0), 1e-12);
}

TEST(ScanPoints, NanAndInfinityRangesAreDroppedOrCleared)
{
  const OccupancyGrid grid = test_world::world();
  const Pose2D truth{3.0, 2.0, 0.4};
  RangeScan ranges = test_world::rangesAt(grid, truth);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  int expected_invalid = 0, expected_clear = 0;
  for (std::size_t i = 0; i < ranges.ranges.size(); ++i)
  {
    if (i % 3 == 0)
      ranges.ranges[i] = nan, ++expected_invalid;
    else if (i % 7 == 0)
      ranges.ranges[i] = inf, ++expected_clear;
    else if (i % 11 == 0)
      ranges.ranges[i] = -inf, ++expected_invalid;
    else if (i % 13 == 0)
      ranges.ranges[i] = 0.01f, ++expected_invalid;  // below range_min
  }
  for (std::size_t i = 0; i < ranges.ranges.size(); ++i)  // and those that saw nothing anyway
    expected_clear += i % 7 != 0 && std::isinf(ranges.ranges[i]) && ranges.ranges[i] > 0 ? 1 : 0;
  const ScanPoints scan = toScanPoints(ranges, test_world::kMount);
  EXPECT_EQ(scan.invalid, expected_invalid);
  EXPECT_EQ(static_cast<int>(scan.clear.size()), expected_clear);
  EXPECT_EQ(static_cast<int>(scan.hits.size() + scan.clear.size()) + scan.invalid,
            static_cast<int>(ranges.ranges.size()));
  for (const Eigen::Vector2d& p : scan.hits)
    EXPECT_TRUE(p.allFinite());
  for (const Eigen::Vector2d& p : scan.clear)  // range_max from the laser
    EXPECT_NEAR((p - Eigen::Vector2d(test_world::kMount.x, test_world::kMount.y)).norm(),
                ranges.range_max, 1e-9);
  // What is left still recovers the pose.
  const ScanMatcher matcher = matcherFor(grid);
  const MatchResult result = matcher.search(scan, Pose2D{truth.x + 0.2, truth.y - 0.2, 0.6});
  ASSERT_TRUE(result.valid) << result.error;
  expectNear(truth, result.pose, "half the beams bad");
}

TEST(ScanPoints, AllBadOrBadLimitsGiveNoPointsAndAnInvalidMatch)
{
  RangeScan ranges;
  ranges.angle_min = -M_PI;
  ranges.angle_increment = 2.0 * M_PI / 360.0;
  ranges.range_min = 0.05;
  ranges.range_max = 6.0;
  ranges.ranges.assign(360, std::numeric_limits<float>::quiet_NaN());
  const ScanPoints nans = toScanPoints(ranges, test_world::kMount);
  EXPECT_EQ(nans.invalid, 360);
  EXPECT_TRUE(nans.hits.empty());
  const ScanMatcher matcher = matcherFor(test_world::world());
  const MatchResult result = matcher.search(nans, Pose2D{3.0, 2.0, 0.0});
  EXPECT_FALSE(result.valid);
  EXPECT_NE(result.error.find("usable returns"), std::string::npos) << result.error;

  ranges.ranges.assign(360, 2.0f);
  ranges.range_max = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(toScanPoints(ranges, test_world::kMount).invalid, 360);
  ranges.range_max = 6.0;
  ranges.angle_increment = std::numeric_limits<double>::infinity();
  EXPECT_EQ(toScanPoints(ranges, test_world::kMount).invalid, 360);
}

TEST(ScanMatcher, EmptyFieldGivesAnInvalidMatchNamingIt)
{
  ScanMatcher matcher{ScanMatcherParams()};
  matcher.setField(DistanceField(OccupancyGrid(), 65, 0.5));
  const ScanPoints scan = test_world::scanAt(test_world::world(), Pose2D{3.0, 2.0, 0.4});
  for (const MatchResult& result :
       {matcher.refine(scan, Pose2D{3.0, 2.0, 0.4}), matcher.search(scan, Pose2D{3.0, 2.0, 0.4})})
  {
    EXPECT_FALSE(result.valid);
    EXPECT_NE(result.error.find("no wall"), std::string::npos) << result.error;
    EXPECT_DOUBLE_EQ(result.pose.x, 3.0);
  }
}

TEST(ScanMatcherParams, RejectsBadValuesNamingThem)
{
  auto rejects = [](void (*change)(ScanMatcherParams&), const std::string& name)
  {
    ScanMatcherParams params;
    change(params);
    expectRejected(params, name);
  };
  rejects([](ScanMatcherParams& p) { p.max_residual = 0.0; }, "max_residual");
  rejects([](ScanMatcherParams& p) { p.max_iterations = 0; }, "max_iterations");
  rejects([](ScanMatcherParams& p) { p.search_angular_step = -1.0; }, "search_angular_step");
  rejects([](ScanMatcherParams& p) { p.search_angular_window = 4.0; }, "search_angular_window");
  rejects([](ScanMatcherParams& p) { p.residual_sigma = std::nan(""); }, "residual_sigma");
  rejects([](ScanMatcherParams& p) { p.max_points = 3; }, "max_points");
  EXPECT_NO_THROW(ScanMatcherParams().validate());
}

}  // namespace
}  // namespace diff_drive_nav
