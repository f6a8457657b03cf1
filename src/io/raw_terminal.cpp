#include "diff_drive_nav/io/raw_terminal.h"

#include <poll.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <stdexcept>

namespace diff_drive_nav
{
namespace
{
// What the signal handler needs: plain globals, since a handler gets no context.
int g_fd = -1;
termios g_saved{};
volatile std::sig_atomic_t g_signal = 0;

constexpr std::array<int, 4> kTerminationSignals{SIGINT, SIGTERM, SIGHUP, SIGQUIT};
std::array<struct sigaction, kTerminationSignals.size()> g_previous_actions{};

/// Only async-signal-safe calls here (tcsetattr, signal, raise).
void onTerminationSignal(int signal)
{
  tcsetattr(g_fd, TCSANOW, &g_saved);
  if (g_signal != 0)
  {
    // The owner did not get to quit after the first signal (e.g. it hangs): let this one kill.
    std::signal(signal, SIG_DFL);
    std::raise(signal);
    return;
  }
  g_signal = signal;
}

[[noreturn]] void throwSystemError(const std::string& what)
{
  throw std::runtime_error(what + ": " + std::strerror(errno));
}

}  // namespace

RawTerminal::RawTerminal(int fd) : fd_(fd)
{
  if (!isatty(fd_))
    throw std::runtime_error("file descriptor " + std::to_string(fd_) + " is not a terminal");
  if (tcgetattr(fd_, &saved_) != 0)
    throwSystemError("cannot read the terminal settings");

  g_fd = fd_;
  g_saved = saved_;
  g_signal = 0;
  struct sigaction action = {};
  action.sa_handler = onTerminationSignal;
  sigemptyset(&action.sa_mask);
  for (std::size_t i = 0; i < kTerminationSignals.size(); ++i)
    sigaction(kTerminationSignals[i], &action, &g_previous_actions[i]);

  termios raw = saved_;
  raw.c_lflag &= ~static_cast<tcflag_t>(ICANON | ECHO | ISIG);
  raw.c_iflag &= ~static_cast<tcflag_t>(IXON);  // ctrl-s would freeze the output otherwise
  raw.c_cc[VMIN] = 0;                           // read() returns what is there, even nothing
  raw.c_cc[VTIME] = 0;
  if (tcsetattr(fd_, TCSANOW, &raw) != 0)
  {
    const int error = errno;
    for (std::size_t i = 0; i < kTerminationSignals.size(); ++i)
      sigaction(kTerminationSignals[i], &g_previous_actions[i], nullptr);
    errno = error;
    throwSystemError("cannot switch the terminal to raw mode");
  }
}

RawTerminal::~RawTerminal()
{
  tcsetattr(fd_, TCSANOW, &saved_);
  for (std::size_t i = 0; i < kTerminationSignals.size(); ++i)
    sigaction(kTerminationSignals[i], &g_previous_actions[i], nullptr);
}

std::string RawTerminal::readAvailable()
{
  std::string bytes;
  // After a signal the terminal is line-buffered again, where read() would wait for Enter.
  if (g_signal != 0)
    return bytes;
  pollfd request{fd_, POLLIN, 0};
  while (poll(&request, 1, 0) > 0 && (request.revents & POLLIN) != 0)
  {
    std::array<char, 64> buffer;
    const ssize_t count = read(fd_, buffer.data(), buffer.size());
    if (count <= 0)
      break;  // end of file (the terminal hung up) or an error: nothing more to read now
    bytes.append(buffer.data(), static_cast<std::size_t>(count));
  }
  return bytes;
}

int RawTerminal::terminationSignal()
{
  return g_signal;
}

}  // namespace diff_drive_nav
