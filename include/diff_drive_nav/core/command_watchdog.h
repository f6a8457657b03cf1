/// \file
/// The command timeout of the motor driver: when no command arrived for `timeout` seconds the
/// robot must stop. Times are plain seconds of whatever clock the caller uses.
#pragma once

namespace diff_drive_nav
{
/// Tracks the time of the last command and tells when it is too old.
class CommandWatchdog
{
public:
  /// \param timeout  Longest allowed gap between commands [s], > 0
  explicit CommandWatchdog(double timeout) : timeout_(timeout) {}

  /// A command arrived at time now [s].
  void feed(double now)
  {
    last_ = now;
    fed_ = true;
  }

  /// True when no command ever arrived, or the last one is older than the timeout.
  bool expired(double now) const { return !fed_ || now - last_ > timeout_; }

  /// True once per expiry: the first call that sees an expired watchdog after a command (so the
  /// caller logs the timeout and resets its loops once, not on every step).
  bool justExpired(double now)
  {
    const bool now_expired = fed_ && now - last_ > timeout_;
    const bool edge = now_expired && !reported_;
    reported_ = now_expired;
    return edge;
  }

private:
  double timeout_;
  double last_ = 0.0;
  bool fed_ = false;
  bool reported_ = false;
};

}  // namespace diff_drive_nav
