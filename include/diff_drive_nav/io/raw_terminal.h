/// \file
/// A terminal in raw mode for keyboard teleoperation (POSIX termios, no ROS): keys arrive one by
/// one without Enter and without echo, and the terminal's own settings come back on every way
/// out, a termination signal included, so a shell (local or over ssh) is never left broken.
#pragma once

#include <termios.h>

#include <string>

namespace diff_drive_nav
{
/// Owns the raw mode of one terminal for its lifetime (one instance per process). Raw here
/// means: no line buffering (ICANON), no echo (ECHO), and no signal keys (ISIG), so that ctrl-c
/// arrives as a byte and the caller can stop the robot before quitting. Output processing is
/// kept, so "\n" still starts a new line.
class RawTerminal
{
public:
  /// Saves the settings of `fd`, switches it to raw mode and installs handlers for SIGINT,
  /// SIGTERM, SIGHUP (the ssh link dropped) and SIGQUIT that restore the settings at once and
  /// record the signal (terminationSignal()); a second such signal ends the process.
  /// \param fd  A file descriptor open on a terminal, e.g. STDIN_FILENO
  /// \throws std::runtime_error when fd is not a terminal or its settings cannot be changed
  explicit RawTerminal(int fd);

  /// Restores the saved settings and the previous signal handlers.
  ~RawTerminal();

  RawTerminal(const RawTerminal&) = delete;
  RawTerminal& operator=(const RawTerminal&) = delete;

  /// The bytes typed since the last call; never blocks (empty when there are none, or once a
  /// termination signal has restored the line-buffered mode).
  std::string readAvailable();

  /// The termination signal that arrived since construction, or 0.
  static int terminationSignal();

private:
  int fd_;
  termios saved_{};
};

}  // namespace diff_drive_nav
