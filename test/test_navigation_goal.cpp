// The move_base server's ROS-free parts: move_base's quaternion rules, the parameters and their
// YAML, the bounded recovery budget, the waypoint counter and the progress along a trajectory.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "diff_drive_nav/core/navigation_goal.h"
#include "expect_rejected.h"
#include "reference_curves.h"

namespace diff_drive_nav
{
namespace
{
constexpr double kPi = 3.14159265358979323846;

bool contains(const std::string& text, const std::string& part)
{
  return text.find(part) != std::string::npos;
}

TEST(QuaternionProblem, AcceptsUnitAndUnnormalisedYawQuaternions)
{
  EXPECT_EQ(quaternionProblem({0.0, 0.0, 0.0, 1.0}), "");
  EXPECT_EQ(quaternionProblem({0.0, 0.0, std::sin(0.6), std::cos(0.6)}), "");
  // Not normalised: accepted and normalised (move_base normalises too).
  EXPECT_EQ(quaternionProblem({0.0, 0.0, 0.0, 2.0}), "");
  EXPECT_EQ(quaternionProblem({0.0, 0.0, 3.0, 0.0}), "");
  // A tilt within move_base's 1e-3 on the vertical: 2 (x^2 + y^2) = 8e-4.
  EXPECT_EQ(quaternionProblem({0.02, 0.0, 0.0, 1.0}), "");
}

TEST(QuaternionProblem, RejectsNaNZeroLengthAndTiltedQuaternions)
{
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(contains(quaternionProblem({0.0, 0.0, nan, 1.0}), "NaN"));
  EXPECT_TRUE(contains(quaternionProblem({0.0, 0.0, 0.0, std::numeric_limits<double>::infinity()}),
                       "NaN or infinite"));
  EXPECT_TRUE(contains(quaternionProblem({0.0, 0.0, 0.0, 0.0}), "length close to zero"));
  EXPECT_TRUE(contains(quaternionProblem({0.0, 0.0, 0.0, 9e-4}), "length close to zero"));
  // Rolled by 90 degrees: the vertical axis ends horizontal.
  EXPECT_TRUE(contains(quaternionProblem({std::sin(kPi / 4), 0.0, 0.0, std::cos(kPi / 4)}),
                       "tilts the vertical axis"));
  // Just beyond the 1e-3 band: 2 (x^2 + y^2) / |q|^2 = 1.2e-3.
  EXPECT_TRUE(contains(quaternionProblem({0.0, std::sqrt(6e-4), 0.0, 1.0}), "tilts"));
}

TEST(QuaternionProblem, YawOfAnUnnormalisedQuaternionIsThatOfTheNormalisedOne)
{
  EXPECT_NEAR(yawOfValidQuaternion({0.0, 0.0, 0.0, 2.0}), 0.0, 1e-12);
  EXPECT_NEAR(std::abs(yawOfValidQuaternion({0.0, 0.0, 3.0, 0.0})), kPi, 1e-12);
  EXPECT_NEAR(yawOfValidQuaternion({0.0, 0.0, 5.0 * std::sin(0.4), 5.0 * std::cos(0.4)}), 0.8,
              1e-12);
}

TEST(PositionProblem, NamesANonFiniteCoordinate)
{
  EXPECT_EQ(positionProblem(1.0, 2.0, 0.0), "");
  EXPECT_TRUE(contains(positionProblem(std::nan(""), 2.0, 0.0), "NaN"));
  EXPECT_TRUE(contains(positionProblem(1.0, 2.0, -std::numeric_limits<double>::infinity()), "NaN"));
}

TEST(NavigationServerParams, YamlHoldsTheStructDefaults)
{
  const NavigationServerParams defaults;
  const YAML::Node yaml =
      YAML::LoadFile(std::string(PACKAGE_SOURCE_DIR) + "/config/move_base.yaml");
  EXPECT_EQ(yaml.size(), 11u) << "config/move_base.yaml: keys differ from the struct's";
  EXPECT_EQ(yaml["global_frame"].as<std::string>(), defaults.global_frame);
  EXPECT_EQ(yaml["robot_frame"].as<std::string>(), defaults.robot_frame);
  EXPECT_DOUBLE_EQ(yaml["feedback_rate"].as<double>(), defaults.feedback_rate);
  EXPECT_DOUBLE_EQ(yaml["transform_timeout"].as<double>(), defaults.transform_timeout);
  EXPECT_DOUBLE_EQ(yaml["plan_timeout"].as<double>(), defaults.plan_timeout);
  EXPECT_DOUBLE_EQ(yaml["controller_timeout"].as<double>(), defaults.controller_timeout);
  EXPECT_DOUBLE_EQ(yaml["pose_timeout"].as<double>(), defaults.pose_timeout);
  EXPECT_DOUBLE_EQ(yaml["max_blocked_time"].as<double>(), defaults.max_blocked_time);
  EXPECT_DOUBLE_EQ(yaml["brake_timeout"].as<double>(), defaults.brake_timeout);
  EXPECT_DOUBLE_EQ(yaml["waypoint_tolerance"].as<double>(), defaults.waypoint_tolerance);
  EXPECT_EQ(yaml["replan_on_map_update"].as<bool>(), defaults.replan_on_map_update);
  EXPECT_NO_THROW(defaults.validate());
}

TEST(NavigationServerParams, ValidateNamesTheBrokenParameter)
{
  const auto expectNamed = [](NavigationServerParams p, const std::string& name)
  { expectRejected(p, name); };
  NavigationServerParams p;
  p.feedback_rate = 4.0;  // below the 5 Hz move_base clients get
  expectNamed(p, "feedback_rate");
  p = {};
  p.max_blocked_time = 0.0;
  expectNamed(p, "max_blocked_time");
  p = {};
  p.plan_timeout = std::nan("");
  expectNamed(p, "plan_timeout");
  p = {};
  p.global_frame = "";
  expectNamed(p, "global_frame");
  p = {};
  p.waypoint_tolerance = -0.1;
  expectNamed(p, "waypoint_tolerance");
}

TEST(SilenceWatch, SilentOnlyOnceQuietOnBothClocks)
{
  SilenceWatch watch;
  watch.heard(100.0, 50.0);
  // Real time factor 10: 0.6 s of wall time without the receiver being scheduled is 6 s of
  // simulated time; the sender is not silent yet.
  EXPECT_FALSE(watch.silentFor(5.0, 106.0, 50.6));
  EXPECT_NEAR(watch.simSilence(106.0), 6.0, 1e-12);
  // Quiet for more than 5 s on both clocks: silent.
  EXPECT_TRUE(watch.silentFor(5.0, 156.0, 55.1));
  // A simulated clock slower than the wall clock: the simulated time decides.
  EXPECT_FALSE(watch.silentFor(5.0, 104.0, 58.0));
  // Heard again: the silence starts over.
  watch.heard(156.0, 55.1);
  EXPECT_FALSE(watch.silentFor(5.0, 160.0, 59.0));
  EXPECT_TRUE(watch.silentFor(5.0, 161.5, 60.5));
}

TEST(BlockageBudget, SumsTheStopsThenRecoversOnceThenGivesUp)
{
  BlockageBudget budget(10.0);
  budget.update(true, 0.0);
  budget.update(false, 6.0);  // 6 s stopped, then free
  budget.update(true, 20.0);
  EXPECT_NEAR(budget.blockedTime(23.0), 9.0, 1e-12);
  EXPECT_FALSE(budget.recover(23.0));  // 9 s < 10 s
  EXPECT_FALSE(budget.giveUp(23.0));
  EXPECT_TRUE(budget.recover(25.0));  // 11 s in all: clear and replan
  EXPECT_TRUE(budget.recovered());
  EXPECT_FALSE(budget.recover(40.0));                 // once only
  EXPECT_NEAR(budget.blockedTime(30.0), 5.0, 1e-12);  // the second budget started at 25 s
  EXPECT_FALSE(budget.giveUp(30.0));
  EXPECT_TRUE(budget.giveUp(35.5));
}

TEST(BlockageBudget, RecoverNowIsTheSameSingleRecovery)
{
  BlockageBudget budget(10.0);
  budget.update(true, 0.0);
  EXPECT_TRUE(budget.recoverNow(3.0));  // a detour found no path: recover at once
  EXPECT_FALSE(budget.recoverNow(4.0));
  EXPECT_FALSE(budget.recover(30.0));
  EXPECT_FALSE(budget.giveUp(12.0));
  EXPECT_TRUE(budget.giveUp(13.5));
}

TEST(BlockageBudget, DrivingTimeDoesNotCount)
{
  BlockageBudget budget(1.0);
  for (int i = 0; i < 100; ++i)
  {
    budget.update(true, i);
    budget.update(false, i + 0.005);  // short stops only: 0.5 s in 100 s
  }
  EXPECT_NEAR(budget.blockedTime(200.0), 0.5, 1e-9);
  EXPECT_FALSE(budget.recover(200.0));
}

TEST(WaypointCounter, PassesTheIntermediateWaypointsInOrderAndNotTheLast)
{
  WaypointCounter counter({{1.0, 0.0, 0.0}, {2.0, 0.0, 0.0}, {3.0, 0.0, 0.0}}, 0.2);
  EXPECT_EQ(counter.current(), 0u);
  EXPECT_EQ(counter.update(1.9, 0.0), 0u);  // near waypoint 1 but waypoint 0 not passed yet
  EXPECT_EQ(counter.update(0.85, 0.1), 1u);
  EXPECT_EQ(counter.current(), 1u);
  EXPECT_EQ(counter.update(2.1, 0.0), 2u);
  EXPECT_EQ(counter.current(), 2u);
  EXPECT_EQ(counter.update(3.0, 0.0), 2u);  // the last one: only the controller's "reached"
  counter.reachedAll();
  EXPECT_EQ(counter.passed(), 3u);
  EXPECT_EQ(counter.current(), 2u);
}

TEST(TrajectoryProgress, RemainingDistanceAndTimeOfAStraightLine)
{
  const StraightReference line(4.0, 10.0);  // s(t) = L (3 tau^2 - 2 tau^3)
  const TrajectoryProgress progress(line, 0.05);
  EXPECT_NEAR(progress.length(), 4.0, 1e-9);
  EXPECT_NEAR(progress.remainingDistance(0.0), 4.0, 1e-9);
  EXPECT_NEAR(progress.remainingDistance(5.0), 2.0, 1e-9);  // half way at half time
  const double tau = 0.3;
  EXPECT_NEAR(progress.remainingDistance(3.0), 4.0 - 4.0 * (3 * tau * tau - 2 * tau * tau * tau),
              1e-3);
  EXPECT_NEAR(progress.remainingDistance(10.0), 0.0, 1e-12);
  EXPECT_NEAR(progress.remainingDistance(50.0), 0.0, 1e-12);  // clamped
  EXPECT_NEAR(progress.remainingTime(3.0), 7.0, 1e-12);
  EXPECT_NEAR(progress.remainingTime(12.0), 0.0, 1e-12);
}

TEST(TrajectoryProgress, ArcLengthOfACircleAndADurationNotAMultipleOfTheStep)
{
  const CircleReference circle(1.0, 0.5, 10.33);  // 5.165 m of arc
  const TrajectoryProgress progress(circle, 0.05);
  EXPECT_NEAR(progress.length(), 0.5 * 10.33, 1e-3);  // chords of 0.025 m on R = 1 m
  EXPECT_NEAR(progress.remainingDistance(4.0), 0.5 * 6.33, 1e-3);
  EXPECT_NEAR(progress.remainingDistance(10.32), 0.005, 1e-4);
}

}  // namespace
}  // namespace diff_drive_nav
