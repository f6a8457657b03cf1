#include "diff_drive_nav/io/serial_port.h"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace diff_drive_nav
{
namespace
{
/// The termios constant of a line speed; throws for a non-standard one.
speed_t baudConstant(int baud)
{
  switch (baud)
  {
    case 9600:
      return B9600;
    case 19200:
      return B19200;
    case 38400:
      return B38400;
    case 57600:
      return B57600;
    case 115200:
      return B115200;
    case 230400:
      return B230400;
    case 460800:
      return B460800;
    case 921600:
      return B921600;
    case 1000000:
      return B1000000;
    case 2000000:
      return B2000000;
    case 4000000:
      return B4000000;
    default:
      throw std::runtime_error("baud = " + std::to_string(baud) + ": not a standard line speed");
  }
}

}  // namespace

bool isStandardBaudRate(int baud)
{
  try
  {
    baudConstant(baud);
    return true;
  }
  catch (const std::runtime_error&)
  {
    return false;
  }
}

namespace
{
/// How long a write may wait for the line to drain before the frame is dropped [ms].
constexpr int kWriteTimeoutMs = 50;
}  // namespace

SerialPort::SerialPort(const std::string& device, int baud)
{
  const speed_t speed = baudConstant(baud);
  fd_ = ::open(device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0)
    throw std::runtime_error(device + ": " + std::strerror(errno));
  termios options{};
  if (::tcgetattr(fd_, &options) != 0)
  {
    const std::string reason = std::strerror(errno);
    ::close(fd_);
    throw std::runtime_error(device + ": not a terminal (" + reason + ")");
  }
  ::cfmakeraw(&options);
  options.c_cflag |= CLOCAL | CREAD;
  options.c_cflag &= ~(CSTOPB | CRTSCTS);
  options.c_cc[VMIN] = 0;
  options.c_cc[VTIME] = 0;
  ::cfsetispeed(&options, speed);
  ::cfsetospeed(&options, speed);
  if (::tcsetattr(fd_, TCSANOW, &options) != 0)
  {
    const std::string reason = std::strerror(errno);
    ::close(fd_);
    throw std::runtime_error(device + ": cannot configure (" + reason + ")");
  }
  ::tcflush(fd_, TCIOFLUSH);  // stale bytes from before we opened it
}

SerialPort::~SerialPort()
{
  if (fd_ >= 0)
    ::close(fd_);
}

SerialPort::ReadResult SerialPort::read(char* buffer, std::size_t capacity, std::size_t& received,
                                        int timeout_ms)
{
  received = 0;
  pollfd descriptor{fd_, POLLIN, 0};
  const int ready = ::poll(&descriptor, 1, timeout_ms);
  if (ready < 0)
    return errno == EINTR ? ReadResult::kTimeout : ReadResult::kClosed;
  if (ready == 0)
    return ReadResult::kTimeout;
  if (descriptor.revents & POLLIN)
  {
    const ssize_t count = ::read(fd_, buffer, capacity);
    if (count > 0)
    {
      received = static_cast<std::size_t>(count);
      return ReadResult::kData;
    }
    if (count < 0 && (errno == EAGAIN || errno == EINTR))
      return ReadResult::kTimeout;
    return ReadResult::kClosed;  // 0 bytes although readable: end of file; or an I/O error
  }
  // POLLHUP / POLLERR / POLLNVAL without data: the other end is gone.
  return ReadResult::kClosed;
}

bool SerialPort::write(const std::string& bytes)
{
  std::size_t written = 0;
  while (written < bytes.size())
  {
    const ssize_t count = ::write(fd_, bytes.data() + written, bytes.size() - written);
    if (count > 0)
    {
      written += static_cast<std::size_t>(count);
      continue;
    }
    if (count < 0 && errno == EINTR)
      continue;
    if (count < 0 && errno == EAGAIN)
    {
      pollfd descriptor{fd_, POLLOUT, 0};
      if (::poll(&descriptor, 1, kWriteTimeoutMs) > 0 && (descriptor.revents & POLLOUT))
        continue;
    }
    return false;
  }
  return true;
}

}  // namespace diff_drive_nav
