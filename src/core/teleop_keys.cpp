#include "diff_drive_nav/core/teleop_keys.h"

#include <algorithm>

namespace diff_drive_nav
{
namespace
{
constexpr char kEscape = 0x1b;
constexpr char kCtrlC = 0x03;  // arrives as a byte: the terminal's ISIG is off in raw mode
constexpr char kCtrlD = 0x04;

std::optional<TeleopKey> plainKey(char byte)
{
  switch (byte)
  {
    case 'w':
    case 'W':
      return TeleopKey::kForward;
    case 's':
    case 'S':
      return TeleopKey::kBackward;
    case 'a':
    case 'A':
      return TeleopKey::kTurnLeft;
    case 'd':
    case 'D':
      return TeleopKey::kTurnRight;
    case ' ':
      return TeleopKey::kStop;
    case 'q':
    case 'Q':
    case '+':
    case '=':
      return TeleopKey::kFaster;
    case 'z':
    case 'Z':
    case '-':
      return TeleopKey::kSlower;
    case 'x':
    case 'X':
    case kCtrlC:
    case kCtrlD:
      return TeleopKey::kQuit;
    default:
      return std::nullopt;
  }
}

/// The key of an escape sequence's final byte (ESC [ A = up, B = down, C = right, D = left).
std::optional<TeleopKey> arrowKey(char final_byte)
{
  switch (final_byte)
  {
    case 'A':
      return TeleopKey::kForward;
    case 'B':
      return TeleopKey::kBackward;
    case 'C':
      return TeleopKey::kTurnRight;
    case 'D':
      return TeleopKey::kTurnLeft;
    default:
      return std::nullopt;
  }
}

/// ECMA-48: a control sequence ends with a byte in 0x40..0x7e; 0x20..0x3f are its parameters.
bool isFinalByte(char byte)
{
  return byte >= 0x40 && byte <= 0x7e;
}

}  // namespace

std::optional<TeleopKey> KeyDecoder::decode(char byte)
{
  switch (state_)
  {
    case State::kPlain:
      if (byte == kEscape)
      {
        state_ = State::kEscape;
        return std::nullopt;
      }
      return plainKey(byte);
    case State::kEscape:
      if (byte == '[' || byte == 'O')
      {
        state_ = State::kSequence;
        return std::nullopt;
      }
      // A lone ESC press followed by an ordinary key: the key counts.
      state_ = State::kPlain;
      return decode(byte);
    case State::kSequence:
      if (!isFinalByte(byte))
        return std::nullopt;
      state_ = State::kPlain;
      return arrowKey(byte);
  }
  return std::nullopt;
}

void TeleopKeyboardParams::validate() const
{
  requirePositive("linear_speed", linear_speed);
  requirePositive("angular_speed", angular_speed);
  requirePositive("linear_step", linear_step);
  requirePositive("angular_step", angular_step);
  requirePositive("rate", rate);
  requireNonNegative("key_timeout", key_timeout);
}

KeyboardTeleop::KeyboardTeleop(const TeleopKeyboardParams& params, const RobotParams& robot)
    : params_(params),
      max_linear_speed_(robot.max_linear_speed),
      max_angular_speed_(robot.max_angular_speed),
      linear_speed_(params.linear_speed),
      angular_speed_(params.angular_speed)
{
  params_.validate();
  stepSpeeds(0);  // a start speed above the robot's limit starts at the limit
}

bool KeyboardTeleop::press(TeleopKey key, double now)
{
  last_key_time_ = now;
  const Twist2D before = command();
  switch (key)
  {
    case TeleopKey::kForward:
      travel_ = 1;
      turn_ = 0;
      break;
    case TeleopKey::kBackward:
      travel_ = -1;
      turn_ = 0;
      break;
    case TeleopKey::kTurnLeft:
      turn_ = 1;
      break;
    case TeleopKey::kTurnRight:
      turn_ = -1;
      break;
    case TeleopKey::kFaster:
      stepSpeeds(1);
      break;
    case TeleopKey::kSlower:
      stepSpeeds(-1);
      break;
    case TeleopKey::kQuit:
      quit_ = true;
      [[fallthrough]];
    case TeleopKey::kStop:
      travel_ = 0;
      turn_ = 0;
      break;
  }
  const Twist2D after = command();
  return after.v != before.v || after.omega != before.omega;
}

bool KeyboardTeleop::stopIfIdle(double now)
{
  if (params_.key_timeout <= 0.0 || !moving() || now - last_key_time_ <= params_.key_timeout)
    return false;
  travel_ = 0;
  turn_ = 0;
  return true;
}

Twist2D KeyboardTeleop::command() const
{
  return {travel_ * linear_speed_, turn_ * angular_speed_};
}

void KeyboardTeleop::stepSpeeds(int steps)
{
  // The floor is one step so that "slower" never stops the robot or reverses it; the min()
  // keeps the range valid when a step is larger than the limit.
  linear_speed_ = std::clamp(linear_speed_ + steps * params_.linear_step,
                             std::min(params_.linear_step, max_linear_speed_), max_linear_speed_);
  angular_speed_ =
      std::clamp(angular_speed_ + steps * params_.angular_step,
                 std::min(params_.angular_step, max_angular_speed_), max_angular_speed_);
}

}  // namespace diff_drive_nav
