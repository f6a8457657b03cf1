#include <gtest/gtest.h>

#include "expect_rejected.h"

#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "diff_drive_nav/core/teleop_keys.h"

namespace diff_drive_nav
{
namespace
{
constexpr double kTolerance = 1e-12;

/// Every key the bytes decode to, in order.
std::vector<TeleopKey> decodeAll(const std::string& bytes)
{
  KeyDecoder decoder;
  std::vector<TeleopKey> keys;
  for (char byte : bytes)
    if (const std::optional<TeleopKey> key = decoder.decode(byte))
      keys.push_back(*key);
  return keys;
}

using Keys = std::vector<TeleopKey>;

TEST(KeyDecoder, LettersInBothCases)
{
  EXPECT_EQ(decodeAll("wWsSaAdD"),
            (Keys{TeleopKey::kForward, TeleopKey::kForward, TeleopKey::kBackward,
                  TeleopKey::kBackward, TeleopKey::kTurnLeft, TeleopKey::kTurnLeft,
                  TeleopKey::kTurnRight, TeleopKey::kTurnRight}));
}

TEST(KeyDecoder, SpeedStopAndQuitKeys)
{
  EXPECT_EQ(decodeAll("qQ+=zZ- xX\x03\x04"),
            (Keys{TeleopKey::kFaster, TeleopKey::kFaster, TeleopKey::kFaster, TeleopKey::kFaster,
                  TeleopKey::kSlower, TeleopKey::kSlower, TeleopKey::kSlower, TeleopKey::kStop,
                  TeleopKey::kQuit, TeleopKey::kQuit, TeleopKey::kQuit, TeleopKey::kQuit}));
}

TEST(KeyDecoder, ArrowKeysInNormalAndApplicationMode)
{
  EXPECT_EQ(decodeAll("\x1b[A\x1b[B\x1b[C\x1b[D"),
            (Keys{TeleopKey::kForward, TeleopKey::kBackward, TeleopKey::kTurnRight,
                  TeleopKey::kTurnLeft}));
  EXPECT_EQ(decodeAll("\x1bOA\x1bOD"), (Keys{TeleopKey::kForward, TeleopKey::kTurnLeft}));
}

TEST(KeyDecoder, ArrowLettersOutsideASequenceAreLetters)
{
  // "A" and "D" alone are the WASD keys, not arrows; "B" and "C" mean nothing.
  EXPECT_EQ(decodeAll("ABCD"), (Keys{TeleopKey::kTurnLeft, TeleopKey::kTurnRight}));
}

TEST(KeyDecoder, ModifiedArrowsCountAsArrows)
{
  EXPECT_EQ(decodeAll("\x1b[1;5A"), Keys{TeleopKey::kForward});  // ctrl + up
}

TEST(KeyDecoder, OtherSequencesAreSwallowedWhole)
{
  // Delete (ESC [ 3 ~) and F5 (ESC [ 1 5 ~) carry no key, and their digits are not keys either;
  // the w after them is.
  EXPECT_EQ(decodeAll("\x1b[3~\x1b[15~w"), Keys{TeleopKey::kForward});
}

TEST(KeyDecoder, ALoneEscapeDoesNotEatTheNextKey)
{
  EXPECT_EQ(decodeAll("\x1bw"), Keys{TeleopKey::kForward});
}

TEST(KeyDecoder, UnmappedBytesGiveNoKey)
{
  EXPECT_TRUE(decodeAll("123\r\nkjl").empty());
}

/// Robot limits of config/robot.yaml: 0.5 m/s, 2.0 rad/s.
KeyboardTeleop defaultTeleop()
{
  return KeyboardTeleop(TeleopKeyboardParams(), RobotParams());
}

/// defaultTeleop() after forward and left: driving an arc.
KeyboardTeleop drivingLeft()
{
  KeyboardTeleop teleop = defaultTeleop();
  teleop.press(TeleopKey::kForward, 0.0);
  teleop.press(TeleopKey::kTurnLeft, 0.0);
  return teleop;
}

/// Whether teleop commands v [m/s] and omega [rad/s] (within kTolerance).
::testing::AssertionResult commands(const KeyboardTeleop& teleop, double v, double omega)
{
  const double actual_v = teleop.command().v;
  const double actual_omega = teleop.command().omega;
  if (std::abs(actual_v - v) <= kTolerance && std::abs(actual_omega - omega) <= kTolerance)
    return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "commands v " << actual_v << ", omega " << actual_omega
                                       << "; expected v " << v << ", omega " << omega;
}

TEST(KeyboardTeleop, StandsStillAtStart)
{
  const KeyboardTeleop teleop = defaultTeleop();
  EXPECT_FALSE(teleop.moving());
  EXPECT_TRUE(commands(teleop, 0.0, 0.0));
  EXPECT_FALSE(teleop.quitRequested());
}

TEST(KeyboardTeleop, ForwardAndBackwardDriveStraightAtTheSpeedLevel)
{
  KeyboardTeleop teleop = defaultTeleop();
  EXPECT_TRUE(teleop.press(TeleopKey::kForward, 0.0));
  EXPECT_TRUE(commands(teleop, 0.2, 0.0));
  EXPECT_TRUE(teleop.moving());
  EXPECT_FALSE(teleop.press(TeleopKey::kForward, 0.0));  // held key: the same command
  EXPECT_TRUE(teleop.press(TeleopKey::kBackward, 0.0));
  EXPECT_NEAR(teleop.command().v, -0.2, kTolerance);
}

TEST(KeyboardTeleop, TurningWhileStandingTurnsOnTheSpot)
{
  KeyboardTeleop teleop = defaultTeleop();
  teleop.press(TeleopKey::kTurnLeft, 0.0);
  EXPECT_TRUE(commands(teleop, 0.0, 1.0));  // counter-clockwise positive
  teleop.press(TeleopKey::kTurnRight, 0.0);
  EXPECT_NEAR(teleop.command().omega, -1.0, kTolerance);
}

TEST(KeyboardTeleop, TurningWhileDrivingIsAnArcAndForwardStraightensIt)
{
  KeyboardTeleop teleop = defaultTeleop();
  teleop.press(TeleopKey::kForward, 0.0);
  teleop.press(TeleopKey::kTurnRight, 0.0);
  EXPECT_TRUE(commands(teleop, 0.2, -1.0));
  teleop.press(TeleopKey::kForward, 0.0);
  EXPECT_TRUE(commands(teleop, 0.2, 0.0));
}

TEST(KeyboardTeleop, StopZeroesTheCommandButKeepsTheSpeedLevels)
{
  KeyboardTeleop teleop = drivingLeft();
  EXPECT_TRUE(teleop.press(TeleopKey::kStop, 0.0));
  EXPECT_FALSE(teleop.moving());
  EXPECT_TRUE(commands(teleop, 0.0, 0.0));
  EXPECT_NEAR(teleop.linearSpeed(), 0.2, kTolerance);
  EXPECT_FALSE(teleop.press(TeleopKey::kStop, 0.0));  // already standing
}

TEST(KeyboardTeleop, SpeedStepsChangeBothLevelsAndTheCommand)
{
  KeyboardTeleop teleop = drivingLeft();
  EXPECT_TRUE(teleop.press(TeleopKey::kFaster, 0.0));
  EXPECT_TRUE(commands(teleop, 0.25, 1.25));
  teleop.press(TeleopKey::kSlower, 0.0);
  teleop.press(TeleopKey::kSlower, 0.0);
  EXPECT_TRUE(commands(teleop, 0.15, 0.75));
}

TEST(KeyboardTeleop, ASpeedStepWhileStandingChangesOnlyTheLevel)
{
  KeyboardTeleop teleop = defaultTeleop();
  EXPECT_FALSE(teleop.press(TeleopKey::kFaster, 0.0));
  EXPECT_NEAR(teleop.linearSpeed(), 0.25, kTolerance);
  teleop.press(TeleopKey::kBackward, 0.0);
  EXPECT_NEAR(teleop.command().v, -0.25, kTolerance);
}

TEST(KeyboardTeleop, SpeedLevelsStopAtTheRobotLimits)
{
  KeyboardTeleop teleop = drivingLeft();
  for (int i = 0; i < 100; ++i)
    teleop.press(TeleopKey::kFaster, 0.0);
  EXPECT_TRUE(commands(teleop, RobotParams().max_linear_speed, RobotParams().max_angular_speed));
  teleop.press(TeleopKey::kBackward, 0.0);
  teleop.press(TeleopKey::kTurnRight, 0.0);
  EXPECT_TRUE(commands(teleop, -RobotParams().max_linear_speed, -RobotParams().max_angular_speed));
}

TEST(KeyboardTeleop, SlowerNeverStopsOrReverses)
{
  KeyboardTeleop teleop = drivingLeft();
  for (int i = 0; i < 100; ++i)
    teleop.press(TeleopKey::kSlower, 0.0);
  EXPECT_TRUE(
      commands(teleop, TeleopKeyboardParams().linear_step, TeleopKeyboardParams().angular_step));
}

TEST(KeyboardTeleop, AStartSpeedAboveTheLimitStartsAtTheLimit)
{
  TeleopKeyboardParams params;
  params.linear_speed = 3.0;
  RobotParams robot;
  robot.max_linear_speed = 0.3;
  KeyboardTeleop teleop(params, robot);
  teleop.press(TeleopKey::kForward, 0.0);
  EXPECT_NEAR(teleop.command().v, 0.3, kTolerance);
}

TEST(KeyboardTeleop, AStepLargerThanTheLimitStaysWithinTheLimit)
{
  TeleopKeyboardParams params;
  params.angular_step = 5.0;
  KeyboardTeleop teleop(params, RobotParams());
  teleop.press(TeleopKey::kTurnLeft, 0.0);
  teleop.press(TeleopKey::kSlower, 0.0);
  EXPECT_NEAR(teleop.command().omega, RobotParams().max_angular_speed, kTolerance);
}

TEST(KeyboardTeleop, QuitStopsAndIsRemembered)
{
  KeyboardTeleop teleop = defaultTeleop();
  teleop.press(TeleopKey::kForward, 0.0);
  EXPECT_TRUE(teleop.press(TeleopKey::kQuit, 0.0));
  EXPECT_TRUE(teleop.quitRequested());
  EXPECT_FALSE(teleop.moving());
}

TEST(KeyboardTeleop, WithoutAKeyTimeoutTheCommandHoldsForever)
{
  KeyboardTeleop teleop = defaultTeleop();
  teleop.press(TeleopKey::kForward, 0.0);
  EXPECT_FALSE(teleop.stopIfIdle(1e6));
  EXPECT_NEAR(teleop.command().v, 0.2, kTolerance);
}

TEST(KeyboardTeleop, AKeyTimeoutStopsTheRobotAfterKeySilence)
{
  TeleopKeyboardParams params;
  params.key_timeout = 0.6;
  KeyboardTeleop teleop(params, RobotParams());
  teleop.press(TeleopKey::kForward, 10.0);
  teleop.press(TeleopKey::kForward, 10.5);  // auto-repeat of a held key
  EXPECT_FALSE(teleop.stopIfIdle(11.1));    // 0.6 s after the last key: still driving
  EXPECT_NEAR(teleop.command().v, 0.2, kTolerance);
  EXPECT_TRUE(teleop.stopIfIdle(11.2));
  EXPECT_FALSE(teleop.moving());
  EXPECT_FALSE(teleop.stopIfIdle(12.0));               // already standing: nothing to stop
  EXPECT_NEAR(teleop.linearSpeed(), 0.2, kTolerance);  // the speed level stays
}

TEST(TeleopKeyboardParams, DefaultsAreValid)
{
  EXPECT_NO_THROW(TeleopKeyboardParams().validate());
}

TEST(TeleopKeyboardParams, RejectsNonPositiveOrNonFiniteValues)
{
  const double nan = std::numeric_limits<double>::quiet_NaN();
  TeleopKeyboardParams params;
  params.linear_speed = 0.0;
  expectRejected(params, "linear_speed");
  params = TeleopKeyboardParams();
  params.angular_speed = -1.0;
  expectRejected(params, "angular_speed");
  params = TeleopKeyboardParams();
  params.linear_step = nan;
  expectRejected(params, "linear_step");
  params = TeleopKeyboardParams();
  params.angular_step = 0.0;
  expectRejected(params, "angular_step");
  params = TeleopKeyboardParams();
  params.rate = -10.0;
  expectRejected(params, "rate");
  params = TeleopKeyboardParams();
  params.key_timeout = -0.1;
  expectRejected(params, "key_timeout");
}

TEST(TeleopKeyboardParams, AZeroKeyTimeoutIsValid)
{
  TeleopKeyboardParams params;
  params.key_timeout = 0.0;
  EXPECT_NO_THROW(params.validate());
}

TEST(TeleopKeyboardParams, TheTeleopRefusesInvalidParameters)
{
  TeleopKeyboardParams params;
  params.linear_step = -0.05;
  EXPECT_THROW(KeyboardTeleop(params, RobotParams()), std::invalid_argument);
}

}  // namespace
}  // namespace diff_drive_nav
