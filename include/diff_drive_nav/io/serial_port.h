/// \file
/// A raw serial port (POSIX termios): 8N1, no flow control, no echo, no line discipline.
/// ROS-free; the motor driver's serial backend uses it.
#pragma once

#include <cstddef>
#include <string>

namespace diff_drive_nav
{
/// True for the line speeds SerialPort accepts (9600 ... 4000000 bit/s).
bool isStandardBaudRate(int baud);

/// Owns one open serial device. Not copyable; moving is not needed.
class SerialPort
{
public:
  /// Opens and configures the device.
  /// \param device  Path of the device (a tty, or a pseudo-terminal such as socat's link)
  /// \param baud    Line speed [bit/s], one of the standard rates (9600 ... 4000000)
  /// \throws std::runtime_error naming the device and the reason when it cannot be opened
  SerialPort(const std::string& device, int baud);
  ~SerialPort();
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  /// What a read found.
  enum class ReadResult
  {
    kData,     ///< bytes were read
    kTimeout,  ///< nothing arrived within the timeout
    kClosed,   ///< the device is gone (hang-up, I/O error): close it and reopen later
  };

  /// Waits up to timeout_ms for bytes and reads what is there.
  /// \param buffer    Destination
  /// \param capacity  Size of buffer [bytes]
  /// \param received  Bytes read (when kData)
  ReadResult read(char* buffer, std::size_t capacity, std::size_t& received, int timeout_ms);

  /// Writes all bytes (or gives up after a short wait when the line is stuck).
  /// \return false when the device is gone or the bytes could not be written
  bool write(const std::string& bytes);

private:
  int fd_ = -1;
};

}  // namespace diff_drive_nav
