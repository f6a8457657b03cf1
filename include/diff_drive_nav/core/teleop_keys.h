/// \file
/// Keyboard teleoperation (SPEC §5), ROS-free: the bytes a terminal sends turned into keys, and
/// the keys turned into a body twist with speed steps and the robot's speed limits.
#pragma once

#include <optional>

#include "diff_drive_nav/core/robot_params.h"
#include "diff_drive_nav/core/types.h"

namespace diff_drive_nav
{
/// What a key press asks for.
enum class TeleopKey
{
  kForward,    ///< w, W, arrow up
  kBackward,   ///< s, S, arrow down
  kTurnLeft,   ///< a, A, arrow left (counter-clockwise, REP 103)
  kTurnRight,  ///< d, D, arrow right
  kStop,       ///< space
  kFaster,     ///< q, Q, +, = (the unshifted +)
  kSlower,     ///< z, Z, -
  kQuit,       ///< x, X, ctrl-c, ctrl-d
};

/// Decodes the byte stream of a terminal in raw mode into keys, one byte at a time, so that a
/// read that splits an escape sequence is handled. Arrow keys arrive as ESC [ A..D (ESC O A..D
/// in the terminal's application mode); other escape sequences (F-keys, Delete, ...) and
/// unmapped bytes are swallowed without a key.
class KeyDecoder
{
public:
  /// \param byte  The next byte read from the terminal
  /// \return The key this byte completes, or nothing (unmapped, or inside an escape sequence)
  std::optional<TeleopKey> decode(char byte);

private:
  enum class State
  {
    kPlain,     ///< Between keys
    kEscape,    ///< After ESC
    kSequence,  ///< After ESC [ or ESC O, until the sequence's final byte
  };
  State state_ = State::kPlain;
};

/// Parameters of teleop_keyboard (config/teleop_keyboard.yaml holds the same defaults).
struct TeleopKeyboardParams
{
  double linear_speed = 0.2;   ///< Forward speed at start [m/s], > 0
  double angular_speed = 1.0;  ///< Turn rate at start [rad/s], > 0
  double linear_step = 0.05;   ///< Change of the forward speed per speed step [m/s], > 0
  double angular_step = 0.25;  ///< Change of the turn rate per speed step [rad/s], > 0
  double rate = 10.0;          ///< Repeat rate of a non-zero command [Hz], > 0
  /// Key silence after which the robot stops [s], >= 0; 0 = never (a key holds until the next).
  /// Set above the terminal's auto-repeat delay (~0.5 s) for hold-to-drive: the robot then
  /// also stops when an ssh link freezes without hanging up.
  double key_timeout = 0.0;

  /// Throws std::invalid_argument naming the first parameter that breaks its rule.
  void validate() const;
};

/// The driver's state at the keyboard: a direction of travel and of turning, each -1, 0 or +1,
/// and a speed level for each that the speed steps move between one step and the robot's
/// limit. Direction keys set a direction rather than add speed because a terminal reports key
/// presses only, never releases: the command holds until the next key.
class KeyboardTeleop
{
public:
  /// \param params  Start speeds and steps (validated)
  /// \param robot   max_linear_speed [m/s] and max_angular_speed [rad/s] bound the speed levels
  KeyboardTeleop(const TeleopKeyboardParams& params, const RobotParams& robot);

  /// Applies one key. Forward / backward set the travel direction and drop the turn (drive
  /// straight); left / right set the turn and keep the travel direction (an arc while moving, a
  /// turn on the spot when standing); stop and quit zero both.
  /// \param now  Time of the key [s], for key_timeout
  /// \return True when the command changed (the caller publishes it at once)
  bool press(TeleopKey key, double now);

  /// With key_timeout > 0: stops the robot when the last key is more than key_timeout old.
  /// \param now  Current time [s], same clock as press()
  /// \return True when this call stopped the robot
  bool stopIfIdle(double now);

  /// The body twist asked for: the directions times the speed levels [m/s, rad/s].
  Twist2D command() const;

  /// True while the command is not zero.
  bool moving() const { return travel_ != 0 || turn_ != 0; }

  /// True after a quit key.
  bool quitRequested() const { return quit_; }

  /// Speed level of travel [m/s], in [min(linear_step, max_linear_speed), max_linear_speed].
  double linearSpeed() const { return linear_speed_; }

  /// Speed level of turning [rad/s], in [min(angular_step, max_angular_speed), max_angular_speed].
  double angularSpeed() const { return angular_speed_; }

private:
  /// Moves both speed levels by `steps` steps (+1 faster, -1 slower), within their bounds.
  void stepSpeeds(int steps);

  TeleopKeyboardParams params_;
  double max_linear_speed_;
  double max_angular_speed_;
  double linear_speed_;
  double angular_speed_;
  int travel_ = 0;              ///< +1 forward, -1 backward, 0 standing
  int turn_ = 0;                ///< +1 left (counter-clockwise), -1 right, 0 straight
  double last_key_time_ = 0.0;  ///< [s]
  bool quit_ = false;
};

}  // namespace diff_drive_nav
