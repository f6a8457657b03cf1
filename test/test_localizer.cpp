#include <gtest/gtest.h>

#include "expect_rejected.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <unistd.h>

#include "diff_drive_nav/core/angles.h"
#include "diff_drive_nav/core/kinematics.h"
#include "diff_drive_nav/core/localizer.h"
#include "diff_drive_nav/core/log_odds_map.h"
#include "diff_drive_nav/io/map_loader.h"
#include "diff_drive_nav/io/map_saver.h"
#include "localization_world.h"

namespace diff_drive_nav
{
namespace
{
/// Required: localisation error RMS < 2 cm, worst < 5 cm, heading < 1 deg.
constexpr double kWorstPosition = 0.05;
constexpr double kWorstHeading = M_PI / 180.0;

/// A drive through the world: straight, turning, straight (poses 0.1 s apart at ~0.3 m/s).
std::vector<Pose2D> tour()
{
  std::vector<Pose2D> poses;
  Pose2D pose{1.0, 1.0, 0.0};
  for (int i = 0; i < 150; ++i)
  {
    poses.push_back(pose);
    const Twist2D twist{0.3, i >= 25 && i < 45 ? 0.6 : 0.0};
    pose = integrateUnicycle(pose, twist, 0.1);
  }
  return poses;
}

/// A mapping localizer's parameters from `start`, its field rebuilt at every scan.
LocalizerParams mappingParams(const Pose2D& start)
{
  LocalizerParams params;
  params.mode = LocalizerMode::kMapping;
  params.initial_pose = start;
  params.field_update_interval = 0.0;
  return params;
}

/// Odometry that drifts: 5 % long and turning 5 % too much, expressed from the start.
std::vector<Pose2D> driftingOdometry(const std::vector<Pose2D>& truth)
{
  std::vector<Pose2D> odom{Pose2D{}};
  for (std::size_t i = 1; i < truth.size(); ++i)
  {
    const Pose2D& a = truth[i - 1];
    const Pose2D& b = truth[i];
    const double c = std::cos(a.theta), s = std::sin(a.theta);
    const Pose2D step{1.05 * (c * (b.x - a.x) + s * (b.y - a.y)),
                      1.05 * (-s * (b.x - a.x) + c * (b.y - a.y)),
                      1.05 * angleDifference(b.theta, a.theta)};
    odom.push_back(composePoses(odom.back(), step));
  }
  return odom;
}

double positionError(const Pose2D& a, const Pose2D& b)
{
  return std::hypot(a.x - b.x, a.y - b.y);
}

/// Whether update is good and within kWorstPosition and kWorstHeading of truth.
::testing::AssertionResult localisedAt(const LocalizerUpdate& update, const Pose2D& truth)
{
  if (!update.good)
    return ::testing::AssertionFailure() << "not good: " << update.problem;
  const double position = positionError(update.pose, truth);
  const double heading = std::abs(angleDifference(update.pose.theta, truth.theta));
  if (position < kWorstPosition && heading < kWorstHeading)
    return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "off by " << position << " m, " << heading << " rad";
}

TEST(Localizer, WaitsForAMapThenRecoversAnInitialErrorAndTracksDriftingOdometry)
{
  const OccupancyGrid grid = test_world::world();
  const std::vector<Pose2D> truth = tour();
  const std::vector<Pose2D> odom = driftingOdometry(truth);
  LocalizerParams params;
  params.initial_pose = {truth[0].x + 0.3, truth[0].y - 0.1, truth[0].theta + 0.26};  // 15 deg
  Localizer localizer(params);
  const ScanPoints first = test_world::scanAt(grid, truth[0]);
  LocalizerUpdate update = localizer.process(first, odom[0], 0.0);
  EXPECT_EQ(update.state, LocalizerState::kWaitingForMap);
  EXPECT_FALSE(update.publish);

  localizer.setMap(grid);
  EXPECT_EQ(localizer.state(), LocalizerState::kInitializing);
  double odom_worst = 0.0;
  for (std::size_t i = 0; i < truth.size(); ++i)
  {
    update = localizer.process(test_world::scanAt(grid, truth[i], 10 + i), odom[i], 0.1 * i);
    EXPECT_EQ(update.searched, i == 0) << i;
    ASSERT_TRUE(localisedAt(update, truth[i])) << i;
    EXPECT_EQ(update.state, LocalizerState::kTracking);
    EXPECT_TRUE(update.publish);
    const Pose2D dead_reckoned = composePoses(truth[0], odom[i]);
    odom_worst = std::max(odom_worst, positionError(dead_reckoned, truth[i]));
  }
  EXPECT_GT(odom_worst, 0.15);  // the odometry alone would be far off: the matcher corrects it
}

TEST(Localizer, TracksThroughOdometryGlitchesBeyondTheGaussNewtonBasin)
{
  // Odometry that is late or wrong for a scan or two (a starved driver, a slipping wheel): the
  // prediction is off by 6 cm and 6 deg, 0.25 m and 20 deg, 0.4 m and 17 deg.
  const OccupancyGrid grid = test_world::world();
  const std::vector<Pose2D> truth = tour();
  std::vector<Pose2D> odom = driftingOdometry(truth);
  const std::vector<std::pair<std::size_t, Pose2D>> glitches{{30, {0.06, 0.0, 0.105}},
                                                             {60, {0.25, -0.05, 0.35}},
                                                             {61, {0.25, -0.05, 0.35}},
                                                             {90, {0.4, 0.1, -0.3}},
                                                             {91, {0.4, 0.1, -0.3}}};
  std::set<std::size_t> disturbed;
  for (const auto& [i, offset] : glitches)
  {
    odom[i] = composePoses(odom[i], offset);
    disturbed.insert({i, i + 1});  // the scan after it predicts from the glitch back
  }
  LocalizerParams params;
  params.initial_pose = truth[0];
  Localizer localizer(params);
  localizer.setMap(grid);
  int searches = 0;
  for (std::size_t i = 0; i < truth.size(); ++i)
  {
    const LocalizerUpdate update =
        localizer.process(test_world::scanAt(grid, truth[i], 40 + i), odom[i], 0.1 * i);
    ASSERT_TRUE(localisedAt(update, truth[i])) << i;
    searches += update.searched ? 1 : 0;
    // Undisturbed scans track with the small window alone.
    if (i > 0 && disturbed.count(i) == 0)
    {
      EXPECT_FALSE(update.searched) << i;
    }
  }
  EXPECT_LE(searches, 1 + static_cast<int>(disturbed.size()));
}

TEST(Localizer, BadMatchesDeadReckonThenLoseThePoseAndASearchFindsItAgain)
{
  const OccupancyGrid grid = test_world::world();
  LocalizerParams params;
  params.initial_pose = {3.0, 2.0, 0.4};
  params.lost_after = 3;
  Localizer localizer(params);
  localizer.setMap(grid);
  const Pose2D truth = params.initial_pose;
  const LocalizerUpdate start = localizer.process(test_world::scanAt(grid, truth), Pose2D{}, 0.0);
  ASSERT_TRUE(start.good);

  // The robot is carried away (the odometry sees nothing): scans from elsewhere do not match.
  const Pose2D elsewhere{8.0, 3.0, -1.0};
  for (int i = 1; i <= 3; ++i)
  {
    const LocalizerUpdate update =
        localizer.process(test_world::scanAt(grid, elsewhere, i), Pose2D{}, 0.1 * i);
    EXPECT_FALSE(update.good);
    EXPECT_NE(update.problem.find("min_quality"), std::string::npos) << update.problem;
    // The dead-reckoned pose is kept, not the bad match.
    EXPECT_LT(positionError(update.pose, start.pose), 1e-9);
    EXPECT_EQ(update.state, i < 3 ? LocalizerState::kTracking : LocalizerState::kLost) << i;
    EXPECT_EQ(update.publish, i < 3) << i;
  }
  // Lost: every scan searches, around the dead-reckoned pose, so not at the far-off truth.
  LocalizerUpdate update = localizer.process(test_world::scanAt(grid, elsewhere, 7), Pose2D{}, 0.5);
  EXPECT_TRUE(update.searched);
  EXPECT_EQ(update.state, LocalizerState::kLost);
  // A pose estimate near the truth (rviz's 2D Pose Estimate): found again.
  localizer.setPose(Pose2D{elsewhere.x - 0.25, elsewhere.y + 0.2, elsewhere.theta - 0.2});
  EXPECT_EQ(localizer.state(), LocalizerState::kInitializing);
  update = localizer.process(test_world::scanAt(grid, elsewhere, 8), Pose2D{}, 0.6);
  ASSERT_TRUE(update.good) << update.problem;
  EXPECT_EQ(update.state, LocalizerState::kTracking);
  EXPECT_LT(positionError(update.pose, elsewhere), 0.01);
}

/// The scan with only its first `keep` returns, the other readings dropped (counted invalid).
/// Not turned into beams without a return: in this world a wall lies within the laser's range
/// of every beam, and clear beams would clear rays through it in mapping.
ScanPoints withReturns(ScanPoints scan, std::size_t keep)
{
  scan.invalid += static_cast<int>(scan.hits.size() - std::min(keep, scan.hits.size()));
  scan.hits.resize(std::min(keep, scan.hits.size()));
  return scan;
}

/// a^-1 * b: the pose b seen from the frame a.
Pose2D relativePose(const Pose2D& a, const Pose2D& b)
{
  const double c = std::cos(a.theta), s = std::sin(a.theta);
  return {c * (b.x - a.x) + s * (b.y - a.y), -s * (b.x - a.x) + c * (b.y - a.y),
          angleDifference(b.theta, a.theta)};
}

constexpr std::size_t kTooFewReturns = kMinMatchPoints - 2;

TEST(Localizer, ScansWithTooFewReturnsCoastOnTheOdometryWithoutCountingAsBadMatches)
{
  const OccupancyGrid grid = test_world::world();
  const std::vector<Pose2D> truth = tour();
  const std::vector<Pose2D> odom = driftingOdometry(truth);
  LocalizerParams params;
  params.initial_pose = truth[0];
  params.lost_after = 3;
  Localizer localizer(params);
  localizer.setMap(grid);
  constexpr std::size_t kSparseFrom = 10, kSparseTo = 40;  // 0.9 m through the turn
  Pose2D last_matched;
  for (std::size_t i = 0; i < 60; ++i)
  {
    const bool sparse = i >= kSparseFrom && i < kSparseTo;
    ScanPoints scan = test_world::scanAt(grid, truth[i], 60 + i);
    ASSERT_GE(scan.hits.size(), static_cast<std::size_t>(kMinMatchPoints)) << i;
    if (sparse)
      scan = withReturns(scan, kTooFewReturns);
    const LocalizerUpdate update = localizer.process(scan, odom[i], 0.1 * i);
    // Tracking throughout: 30 scans in a row too sparse to match are no evidence of being lost.
    EXPECT_EQ(update.state, LocalizerState::kTracking) << i;
    EXPECT_TRUE(update.publish) << i;
    EXPECT_EQ(update.coasted, sparse) << i;
    if (!sparse)
    {
      // The first full scan after the sparse ones matches again from the dead-reckoned pose.
      ASSERT_TRUE(localisedAt(update, truth[i])) << i;
      last_matched = update.pose;
      continue;
    }
    EXPECT_FALSE(update.good) << i;
    EXPECT_FALSE(update.searched) << i;
    EXPECT_EQ(update.match.points, static_cast<int>(kTooFewReturns));
    EXPECT_NE(update.problem.find("coasting on the odometry"), std::string::npos) << update.problem;
    // The pose is the odometry's increment since the last match, applied to that match.
    const Pose2D dead_reckoned =
        composePoses(last_matched, relativePose(odom[kSparseFrom - 1], odom[i]));
    EXPECT_LT(positionError(update.pose, dead_reckoned), 1e-9) << i;
  }
}

TEST(Localizer, ABlindedLaserCoastsOnlyUpToMaxCoastDistanceThenCountsAsBadMatches)
{
  const OccupancyGrid grid = test_world::world();
  const std::vector<Pose2D> truth = tour();
  const std::vector<Pose2D> odom = driftingOdometry(truth);
  LocalizerParams params;
  params.initial_pose = truth[0];
  params.lost_after = 3;
  params.max_coast_distance = 0.3;
  Localizer localizer(params);
  localizer.setMap(grid);
  ASSERT_TRUE(localizer.process(test_world::scanAt(grid, truth[0], 60), odom[0], 0.0).good);
  // From here on every scan is too sparse to match: coasting only while the odometry has
  // travelled up to 0.3 m, then bad matches, and lost after three of them.
  double travelled = 0.0;
  int bad_matches = 0;
  for (std::size_t i = 1; i < truth.size() && bad_matches < params.lost_after; ++i)
  {
    travelled += std::hypot(odom[i].x - odom[i - 1].x, odom[i].y - odom[i - 1].y);
    const ScanPoints scan = withReturns(test_world::scanAt(grid, truth[i], 60 + i), kTooFewReturns);
    const LocalizerUpdate update = localizer.process(scan, odom[i], 0.1 * i);
    EXPECT_FALSE(update.good) << i;
    EXPECT_EQ(update.coasted, travelled <= params.max_coast_distance) << i << ", " << travelled;
    if (update.coasted)
      continue;
    ++bad_matches;
    EXPECT_NE(update.problem.find("max_coast_distance"), std::string::npos) << update.problem;
    EXPECT_EQ(update.state,
              bad_matches == params.lost_after ? LocalizerState::kLost : LocalizerState::kTracking)
        << i;
  }
  ASSERT_EQ(bad_matches, params.lost_after) << "the tour ended first";
  EXPECT_GT(travelled, params.max_coast_distance);
}

TEST(Localizer, ScansTooSparseToMatchDoNotHideTheBadMatchesOfAKidnappedRobot)
{
  const OccupancyGrid grid = test_world::world();
  LocalizerParams params;
  params.initial_pose = {3.0, 2.0, 0.4};
  params.lost_after = 3;
  Localizer localizer(params);
  localizer.setMap(grid);
  ASSERT_TRUE(localizer.process(test_world::scanAt(grid, params.initial_pose), Pose2D{}, 0.0).good);
  // Carried away; its scans from there alternate between full ones that do not match and ones
  // too sparse to match: these neither count nor reset the bad matches in a row.
  const Pose2D elsewhere{8.0, 3.0, -1.0};
  const std::vector<bool> sparse{false, true, false, true, true, false};
  for (std::size_t i = 0; i < sparse.size(); ++i)
  {
    const ScanPoints scan = test_world::scanAt(grid, elsewhere, 70 + i);
    const LocalizerUpdate update = localizer.process(
        sparse[i] ? withReturns(scan, kTooFewReturns) : scan, Pose2D{}, 0.1 * (i + 1));
    EXPECT_FALSE(update.good) << i;
    EXPECT_EQ(update.coasted, sparse[i]) << i;
    const bool third_bad_match = i + 1 == sparse.size();
    EXPECT_EQ(update.state, third_bad_match ? LocalizerState::kLost : LocalizerState::kTracking)
        << i;
  }
  // Lost, a sparse scan does not bring it back either, and no full search is run on it.
  const LocalizerUpdate update = localizer.process(
      withReturns(test_world::scanAt(grid, elsewhere, 79), kTooFewReturns), Pose2D{}, 0.8);
  EXPECT_EQ(update.state, LocalizerState::kLost);
  EXPECT_FALSE(update.publish);
  EXPECT_TRUE(update.coasted);
}

TEST(Localizer, RefusesAnEmptyMapOrOneWithoutWallsNamingIt)
{
  Localizer localizer{LocalizerParams()};
  expectInvalidArgumentNaming([&] { localizer.setMap(OccupancyGrid()); }, "empty");
  expectInvalidArgumentNaming(
      [&] { localizer.setMap(OccupancyGrid(50, 50, 0.05, Pose2D{}, kUnknownCell)); }, "no wall");
  EXPECT_EQ(localizer.state(), LocalizerState::kWaitingForMap);
  EXPECT_THROW(localizer.process(ScanPoints(), Pose2D{std::nan(""), 0.0, 0.0}, 0.0),
               std::invalid_argument);
}

TEST(LocalizerParams, ModeIsParsedByNameAndListedWhenUnknown)
{
  EXPECT_EQ(parseLocalizerMode("localize"), LocalizerMode::kLocalize);
  EXPECT_EQ(parseLocalizerMode("mapping"), LocalizerMode::kMapping);
  EXPECT_EQ(toString(LocalizerMode::kMapping), "mapping");
  EXPECT_EQ(parseLocalizerMode(toString(LocalizerMode::kLocalize)), LocalizerMode::kLocalize);
  expectInvalidArgumentNaming([] { parseLocalizerMode("slam"); },
                              "mode = 'slam': must be one of localize, mapping");
  LocalizerParams params;
  EXPECT_FALSE(params.mapping());
  params.mode = LocalizerMode::kMapping;
  EXPECT_TRUE(params.mapping());
}

TEST(LocalizerParams, RejectsBadValuesNamingThem)
{
  auto rejects = [](void (*change)(LocalizerParams&), const std::string& name)
  {
    LocalizerParams params;
    change(params);
    expectRejected(params, name);
  };
  rejects([](LocalizerParams& p) { p.min_quality = 0.0; }, "min_quality");
  rejects([](LocalizerParams& p) { p.lost_after = 0; }, "lost_after");
  rejects([](LocalizerParams& p) { p.max_coast_distance = 0.0; }, "max_coast_distance");
  rejects([](LocalizerParams& p) { p.field_max_distance = 0.1; }, "field_max_distance");
  rejects([](LocalizerParams& p) { p.tracking_angular_window = 4.0; }, "tracking_angular_window");
  rejects([](LocalizerParams& p) { p.tracking_linear_window = -1.0; }, "tracking_linear_window");
  rejects([](LocalizerParams& p) { p.occupied_threshold = 101; }, "occupied_threshold");
  rejects([](LocalizerParams& p) { p.initial_pose.x = std::nan(""); }, "x, y, theta");
  rejects([](LocalizerParams& p) { p.map.resolution = 0.0; }, "map_resolution");
  rejects([](LocalizerParams& p) { p.map.miss_log_odds = 0.5; },
          "map_miss_log_odds = 0.5: must be < 0");
  rejects([](LocalizerParams& p) { p.map.min_log_odds = 0.0; },
          "map_min_log_odds = 0: must be < 0");
  rejects([](LocalizerParams& p) { p.map.max_size = 1.0; }, "map_max_size");
  rejects([](LocalizerParams& p) { p.map.resolution = 0.005; },
          "map_max_size / map_resolution = 40000: must be <= 20000");
  rejects([](LocalizerParams& p) { p.map.occupied_log_odds = 4.0; },
          "map_occupied_log_odds = 4: must be < map_max_log_odds = 4");
  rejects([](LocalizerParams& p) { p.map.min_log_odds = -0.5; },
          "map_occupied_log_odds = 0.5: must be < -map_min_log_odds = 0.5");
  EXPECT_NO_THROW(LocalizerParams().validate());
}

/// Share of the built map's known cells that agree with the true map (occupied or not), and the
/// share of the true map's free cells the built map knows.
void compare(const OccupancyGrid& built, const OccupancyGrid& truth, double& agreement,
             double& seen)
{
  int known = 0, agree = 0;
  for (int row = 0; row < built.height(); ++row)
    for (int col = 0; col < built.width(); ++col)
    {
      const std::int8_t value = built.at({col, row});
      if (value == kUnknownCell)
        continue;
      double x = 0.0, y = 0.0;
      built.cellCenter({col, row}, x, y);
      CellIndex cell;
      if (!truth.worldToCell(x, y, cell))
        continue;
      ++known;
      agree += (value >= 65) == (truth.at(cell) >= 65) ? 1 : 0;
    }
  int free = 0, free_seen = 0;
  for (int row = 0; row < truth.height(); ++row)
    for (int col = 0; col < truth.width(); ++col)
    {
      if (truth.at({col, row}) != kFreeCell)
        continue;
      ++free;
      double x = 0.0, y = 0.0;
      truth.cellCenter({col, row}, x, y);
      CellIndex cell;
      free_seen += built.worldToCell(x, y, cell) && built.at(cell) != kUnknownCell ? 1 : 0;
    }
  agreement = known > 0 ? static_cast<double>(agree) / known : 0.0;
  seen = free > 0 ? static_cast<double>(free_seen) / free : 0.0;
}

TEST(LogOddsMap, ScansFromKnownPosesBuildTheTrueMapAndLeaveTheRestUnknown)
{
  const OccupancyGrid grid = test_world::world();
  LogOddsMap map{LogOddsMapParams()};
  EXPECT_TRUE(map.empty());
  for (const Pose2D& pose : tour())
    ASSERT_TRUE(map.insert(test_world::scanAt(grid, pose), pose));
  const OccupancyGrid built = map.toOccupancyGrid();
  double agreement = 0.0, seen = 0.0;
  compare(built, grid, agreement, seen);
  EXPECT_GE(agreement, 0.97);  // the required agreement
  EXPECT_GT(seen, 0.3);
  // Behind the south wall (y < 0) no ray has been: unknown, not free.
  CellIndex cell;
  ASSERT_TRUE(built.worldToCell(2.0, -0.5, cell)) << "the grid grew around the first scan";
  EXPECT_EQ(built.at(cell), kUnknownCell);
  // A wall face the tour sees squarely is occupied, the cell in front of it free.
  ASSERT_TRUE(built.worldToCell(3.975, 1.0, cell));
  EXPECT_EQ(built.at(cell), kFreeCell);
  ASSERT_TRUE(built.worldToCell(4.025, 1.0, cell));
  EXPECT_EQ(built.at(cell), kOccupiedCell);
}

TEST(LogOddsMap, GrowsToTakeInWhatTheLaserSeesKeepingOldCells)
{
  const OccupancyGrid grid = test_world::world();
  LogOddsMapParams params;
  params.initial_size = 2.0;
  params.grow_margin = 0.5;
  LogOddsMap map(params);
  const Pose2D a{1.0, 1.0, 0.0};
  map.insert(test_world::scanAt(grid, a), a);
  const OccupancyGrid first = map.toOccupancyGrid();
  // The scan reaches the wall at x = 4 m: the grid grew beyond the 2 m start.
  EXPECT_GT(first.width() * first.resolution(), 3.0);
  const double at_wall = map.logOdds(3.975, 1.0);  // at the wall face: hit or missed
  EXPECT_NE(at_wall, 0.0);
  const Pose2D b{8.5, 6.5, 0.0};
  map.insert(test_world::scanAt(grid, b), b);
  EXPECT_DOUBLE_EQ(map.logOdds(3.975, 1.0), at_wall);  // the old cell moved with the origin
  const OccupancyGrid second = map.toOccupancyGrid();
  CellIndex cell;
  EXPECT_TRUE(second.worldToCell(9.95, 7.5, cell));  // reached the far wall
  EXPECT_FALSE(map.insert(ScanPoints(), Pose2D{std::nan(""), 0.0, 0.0}));
}

/// The map of a drive west of the wall at x = 4.0..4.1 m and along the north of the world west
/// of x = 4 m, where the laser sees past the wall's end into the east part, but never the wall's
/// east face (a ray onto it comes from x > 4.1 m).
LogOddsMap mapSeenFromTheWest(const OccupancyGrid& grid)
{
  LogOddsMap map{LogOddsMapParams()};
  unsigned seed = 1;
  for (double y = 1.0; y <= 4.0; y += 0.5)
    for (const double x : {1.5, 3.0})
    {
      const Pose2D pose{x, y, 0.0};
      map.insert(test_world::scanAt(grid, pose, ++seed), pose);
    }
  for (double x = 1.0; x <= 4.0; x += 0.5)
  {
    const Pose2D pose{x, 7.0, 0.0};
    map.insert(test_world::scanAt(grid, pose, ++seed), pose);
  }
  return map;
}

/// The worst error across the wall (in x) of scans east of it (x = 4.5 m, facing its east face
/// 0.3 m away), each refined from the truth shifted by seed_offset. (Along the wall little is
/// seen there: the east part is mostly unknown.)
double worstEastOfTheWall(const ScanMatcher& matcher, const OccupancyGrid& grid,
                          const Pose2D& seed_offset)
{
  double worst = 0.0;
  unsigned seed = 100;
  for (double y = 1.0; y <= 3.5; y += 0.5)
  {
    const Pose2D truth{4.5, y, M_PI};
    const MatchResult match = matcher.refine(
        test_world::scanAt(grid, truth, ++seed),
        Pose2D{truth.x + seed_offset.x, truth.y + seed_offset.y, truth.theta + seed_offset.theta});
    EXPECT_TRUE(match.valid) << match.error;
    worst = std::max(worst, std::abs(match.pose.x - truth.x));
  }
  return worst;
}

TEST(LogOddsMap, TheMatchingGridClosesTheFarSideOfAWallSeenFromOneSide)
{
  const OccupancyGrid grid = test_world::world();
  const LogOddsMap map = mapSeenFromTheWest(grid);
  const OccupancyGrid built = map.toOccupancyGrid();
  const OccupancyGrid matching = map.toMatchingGrid();
  ASSERT_EQ(matching.width(), built.width());
  ASSERT_EQ(matching.height(), built.height());
  auto at = [](const OccupancyGrid& g, double x, double y)
  {
    CellIndex cell;
    EXPECT_TRUE(g.worldToCell(x, y, cell)) << x << ", " << y;
    return g.at(cell);
  };
  for (double y = 1.0; y <= 3.0; y += 0.05)
  {
    // The wall (x = 4.0..4.1 m) seen from the west: its second cell, which no ray reached, is
    // unknown in the map and a wall to the matcher; what lies behind stays unknown.
    EXPECT_EQ(at(built, 4.075, y), kUnknownCell) << y;
    EXPECT_EQ(at(matching, 4.075, y), kOccupiedCell) << y;
    EXPECT_EQ(at(matching, 4.125, y), kUnknownCell) << y;
    EXPECT_EQ(at(matching, 4.025, y), kOccupiedCell) << y;  // its face column, seen
  }
  // Closed deeper, the unseen cells straight behind it, up to depth, and not past a cell a ray
  // has reached (the rays from the north, past the wall's end, reach x = 4.2 m and on).
  const OccupancyGrid deep = map.toMatchingGrid(4);
  for (double y = 1.0; y <= 3.0; y += 0.05)
  {
    EXPECT_EQ(at(deep, 3.975, y), kFreeCell) << y;
    int closed = 0;
    bool reached = false;  // a cell a ray has reached: the run behind the wall ends there
    for (double x = 4.075; x < 4.4; x += 0.05)
    {
      reached = reached || at(built, x, y) != kUnknownCell;
      if (reached || closed == 4)
        EXPECT_EQ(at(deep, x, y), at(built, x, y)) << x << ", " << y;
      else
      {
        EXPECT_EQ(at(deep, x, y), kOccupiedCell) << x << ", " << y;
        ++closed;
      }
    }
    EXPECT_GE(closed, 2) << y;
  }
  EXPECT_EQ(at(deep, 3.0, 2.0), kFreeCell);
  EXPECT_THROW(map.toMatchingGrid(0), std::invalid_argument);
  // Free space is left alone.
  EXPECT_EQ(at(matching, 3.0, 2.0), kFreeCell);
  EXPECT_EQ(at(matching, 3.875, 2.0), kFreeCell);

  // A wall about 5.4 m away: its returns are about 9 cm apart, and cells in front of its face
  // lie between the rays. They stay unknown to the matcher (closed, the face would move a cell
  // towards the robot there), but for the odd one beside a return that landed in front of the
  // face, with a ray through the next cell along the wall.
  LogOddsMap far{LogOddsMapParams()};
  const Pose2D west_of_the_east_wall{4.5, 4.0, 0.0};
  far.insert(test_world::scanAt(grid, west_of_the_east_wall), west_of_the_east_wall);
  const OccupancyGrid far_built = far.toOccupancyGrid(), far_matching = far.toMatchingGrid();
  int unknown_in_front = 0, closed_in_front = 0;
  for (double y = 2.0; y <= 6.0; y += 0.05)
    if (at(far_built, 9.875, y) == kUnknownCell)
    {
      ++unknown_in_front;
      closed_in_front += at(far_matching, 9.875, y) == kOccupiedCell ? 1 : 0;
    }
  EXPECT_LE(closed_in_front, unknown_in_front / 10);
  EXPECT_GT(unknown_in_front, 10) << "the rays no longer leave cells in front of the wall";
}

TEST(Localizer, AReturnPushedIntoAWallSeenFromOneSideIsPulledBackOut)
{
  // A hall 12 m long in unknown space, mapped from its east end: the laser (6 m) sees only that
  // end wall (x = 11.9..12.0 m), the one wall that fixes x there. A pose 5-7 cm east of the
  // truth puts its returns half a cell or more into the wall.
  const double margin = 0.5;
  OccupancyGrid hall(260, 52, test_world::kResolution, Pose2D{-margin, -margin, 0.0}, kUnknownCell);
  test_world::fillBox(hall, 0.0, 0.0, 12.0, 1.6);
  test_world::fillBox(hall, 0.1, 0.1, 11.9, 1.5, kFreeCell);
  LogOddsMap map{LogOddsMapParams()};
  unsigned seed = 1;
  for (double x = 9.0; x <= 11.5; x += 0.25)
  {
    const Pose2D pose{x, 0.8, 0.0};
    map.insert(test_world::scanAt(hall, pose, ++seed), pose);
  }
  const LocalizerParams params;
  const auto threshold = static_cast<std::int8_t>(params.occupied_threshold);
  auto worstOn = [&](const OccupancyGrid& grid)
  {
    ScanMatcher matcher(params.matcher);
    matcher.setField(DistanceField(grid, threshold, params.field_max_distance));
    double worst = 0.0;
    const Pose2D truth{10.8, 0.8, 0.0};
    const ScanPoints scan = test_world::scanAt(hall, truth, 99);
    for (const double offset : {0.05, 0.07, -0.05})
    {
      const MatchResult match = matcher.refine(scan, Pose2D{truth.x + offset, truth.y, 0.0});
      EXPECT_TRUE(match.valid) << match.error;
      worst = std::max(worst, std::abs(match.pose.x - truth.x));
    }
    return worst;
  };
  // Closed one cell deep, the wall was two cells thick to the field, flat between their
  // centres: the offset stayed.
  EXPECT_GT(worstOn(map.toMatchingGrid(1)), 0.03) << "the scenario no longer shows the flat wall";
  // The localizer's depth (max_residual / resolution = 4 cells).
  EXPECT_LT(worstOn(map.toMatchingGrid(4)), 0.01);
  // The map as saved (no rays, unknown behind its walls), as the localizer on a known map
  // matches it.
  const OccupancyGrid saved = map.toOccupancyGrid();
  EXPECT_GT(worstOn(saved), 0.03) << "the scenario no longer shows the flat wall";
  EXPECT_LT(worstOn(closeFarSidesOfWalls(saved, threshold, 4)), 0.01);
}

TEST(Localizer, AWallSeenFromOneSideDoesNotPullAScanOfItsOtherSide)
{
  // To a field of the built map, whose cells no ray has reached are unknown (no surface), the
  // wall's east face (x = 4.1 m) is at x = 4.05 m, where its seen cells end: the returns on it pull
  // the pose by 5 cm.
  const OccupancyGrid grid = test_world::world();
  LogOddsMap map = mapSeenFromTheWest(grid);
  const LocalizerParams params;
  const auto threshold = static_cast<std::int8_t>(params.occupied_threshold);
  auto matcherOn = [&](bool matching_grid)
  {
    ScanMatcher matcher(params.matcher);
    matcher.setField(DistanceField(matching_grid ? map.toMatchingGrid() : map.toOccupancyGrid(),
                                   threshold, params.field_max_distance));
    return matcher;
  };
  const Pose2D at_truth{0.0, 0.0, 0.0};
  EXPECT_LT(worstEastOfTheWall(matcherOn(true), grid, at_truth), 0.01);
  EXPECT_GT(worstEastOfTheWall(matcherOn(false), grid, at_truth), 0.04)
      << "the scenario no longer shows the pull it guards against";

  // Once a scan from the east has reached the face, it is matched against: an offset across
  // it is corrected.
  const Pose2D east{4.5, 2.0, M_PI};
  map.insert(test_world::scanAt(grid, east, 99), east);
  EXPECT_LT(worstEastOfTheWall(matcherOn(true), grid, Pose2D{0.03, 0.0, 0.0}), 0.01);
}

TEST(Localizer, MappingFromNothingTracksItsOwnMapUnderDriftingOdometry)
{
  const OccupancyGrid grid = test_world::world();
  const std::vector<Pose2D> truth = tour();
  const std::vector<Pose2D> odom = driftingOdometry(truth);
  const LocalizerParams params = mappingParams(truth[0]);
  Localizer localizer(params);
  EXPECT_TRUE(localizer.builtMap().data().empty());
  for (std::size_t i = 0; i < truth.size(); ++i)
  {
    const LocalizerUpdate update =
        localizer.process(test_world::scanAt(grid, truth[i], 20 + i), odom[i], 0.1 * i);
    ASSERT_TRUE(localisedAt(update, truth[i])) << i;
  }
  EXPECT_GT(localizer.mapScans(), 20);
  double agreement = 0.0, seen = 0.0;
  compare(localizer.builtMap(), grid, agreement, seen);
  EXPECT_GE(agreement, 0.97);
}

TEST(Localizer, MappingAddsScansTooSparseToMatchAtThePredictionWhileTrackingOnly)
{
  const OccupancyGrid grid = test_world::world();
  const std::vector<Pose2D> truth = tour();
  const std::vector<Pose2D> odom = driftingOdometry(truth);
  LocalizerParams params = mappingParams(truth[0]);
  params.lost_after = 3;
  Localizer localizer(params);
  constexpr std::size_t kSparseFrom = 10, kSparseTo = 30;
  int scans_before = 0, scans_after = 0;  // added before and after the sparse scans
  for (std::size_t i = 0; i < 50; ++i)
  {
    const bool sparse = i >= kSparseFrom && i < kSparseTo;
    if (i == kSparseFrom)
      scans_before = localizer.mapScans();
    const ScanPoints scan = test_world::scanAt(grid, truth[i], 80 + i);
    const LocalizerUpdate update =
        localizer.process(sparse ? withReturns(scan, kTooFewReturns) : scan, odom[i], 0.1 * i);
    EXPECT_EQ(update.state, LocalizerState::kTracking) << i;
    EXPECT_EQ(update.coasted, sparse) << i;
    if (i + 1 == kSparseTo)
      scans_after = localizer.mapScans();
    if (!sparse)
      ASSERT_TRUE(localisedAt(update, truth[i])) << i;
  }
  // The 0.6 m driven on sparse scans went into the map, every map_update_distance (5 cm).
  EXPECT_GE(scans_after - scans_before, 10);
  double agreement = 0.0, seen = 0.0;
  compare(localizer.builtMap(), grid, agreement, seen);
  EXPECT_GE(agreement, 0.97);

  // Carried away: lost after lost_after bad matches; then its sparse scans go into no map.
  const Pose2D elsewhere{8.0, 3.0, -1.0};
  LocalizerUpdate update;
  for (int i = 0; i < params.lost_after; ++i)
    update = localizer.process(test_world::scanAt(grid, elsewhere, 90 + i), odom[49], 5.0 + i);
  ASSERT_EQ(update.state, LocalizerState::kLost);
  const int scans_lost = localizer.mapScans();
  for (int i = 0; i < 5; ++i)
  {
    // The odometry moves, so that each would be far enough from the last one added.
    const Pose2D moving = composePoses(odom[49], Pose2D{0.1 * (i + 1), 0.0, 0.0});
    update = localizer.process(withReturns(test_world::scanAt(grid, elsewhere, 95 + i), 8), moving,
                               6.0 + i);
    EXPECT_TRUE(update.coasted);
    EXPECT_FALSE(update.map_changed);
    EXPECT_EQ(update.state, LocalizerState::kLost);
  }
  EXPECT_EQ(localizer.mapScans(), scans_lost);
}

TEST(MapSaver, WritesAMapServerMapThatLoadsBackUnchanged)
{
  OccupancyGrid grid(37, 21, 0.05, Pose2D{-1.25, 2.5, 0.0}, kUnknownCell);
  for (int row = 0; row < grid.height(); ++row)
    for (int col = 0; col < grid.width(); ++col)
      grid.set({col, row}, (col * 7 + row * 3) % 5 == 0 ? kOccupiedCell
                           : (col + row) % 3 == 0       ? kUnknownCell
                                                        : kFreeCell);
  const std::string base =
      (std::filesystem::temp_directory_path() / ("localizer_map_" + std::to_string(::getpid())))
          .string();
  const std::string yaml = saveMapYaml(grid, base);
  EXPECT_EQ(yaml, base + ".yaml");
  const OccupancyGrid loaded = loadMapYaml(yaml);
  EXPECT_EQ(loaded.width(), grid.width());
  EXPECT_EQ(loaded.height(), grid.height());
  EXPECT_DOUBLE_EQ(loaded.resolution(), grid.resolution());
  EXPECT_DOUBLE_EQ(loaded.origin().x, grid.origin().x);
  EXPECT_DOUBLE_EQ(loaded.origin().y, grid.origin().y);
  EXPECT_EQ(loaded.data(), grid.data());
  std::remove(yaml.c_str());
  std::remove((base + ".pgm").c_str());
  EXPECT_THROW(saveMapYaml(OccupancyGrid(), base), std::invalid_argument);
  EXPECT_THROW(saveMapYaml(grid, "/nonexistent-folder/x"), std::invalid_argument);
}

}  // namespace
}  // namespace diff_drive_nav
