/// \file
/// The motor driver's serial backend: talks the line protocol of docs/serial_protocol.md with a
/// motor-controller board. A background thread reads the port, parses frames and turns encoder
/// frames into samples; it reopens the port while it is gone. ROS-free: the clock and the log
/// come in as functions.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "diff_drive_nav/core/motor_backend.h"
#include "diff_drive_nav/core/serial_protocol.h"
#include "diff_drive_nav/io/serial_port.h"

namespace diff_drive_nav
{
/// Where the board is and how it counts.
struct SerialBackendParams
{
  std::string port = "/dev/ttyUSB0";  ///< Serial device
  int baud = 115200;                  ///< Line speed [bit/s]
  int ticks_per_revolution = 4096;    ///< Encoder ticks per wheel revolution, > 0
  double reconnect_period = 1.0;      ///< Wait between attempts to (re)open the port [s], > 0
  /// Fastest commanded wheel speed (robot.yaml max_wheel_speed) [rad/s], > 0: encoder counts
  /// moving faster than kEncoderSpeedMargin times this are refused as implausible.
  double max_wheel_speed = 15.0;
  /// Lifetime of a CMD frame on the board's clock [s], > 0: a command that waited longer in a
  /// buffer (a board that stopped reading) is dropped by the board instead of applied.
  double command_lifetime = 0.1;
};

/// Encoder counts may move this many times faster than max_wheel_speed (a wheel pushed, or
/// spinning freely at the full supply) before a frame is refused.
constexpr double kEncoderSpeedMargin = 2.0;

enum class LogLevel
{
  kInfo,
  kWarn,
  kError,
};

class SerialMotorBackend : public MotorBackend
{
public:
  using Clock = std::function<double()>;  ///< The driver's clock [s]
  using Logger = std::function<void(LogLevel, const std::string&)>;

  /// Starts the reader thread, which opens the port (and keeps retrying).
  SerialMotorBackend(const SerialBackendParams& params, Clock clock, Logger log);
  /// A backend with no port and no reader thread: bytes reach it only through receive(), and
  /// commands go nowhere. For the tests and the fuzz harness of the receive path.
  static std::unique_ptr<SerialMotorBackend> withoutPort(const SerialBackendParams& params,
                                                         Clock clock, Logger log);
  /// Commands 0 V, stops the thread, closes the port.
  ~SerialMotorBackend() override;

  void command(const WheelVoltages& voltages) override;
  void takeSamples(std::vector<EncoderSample>& samples) override;
  std::string status() const override;

  /// What the reader thread does with the bytes it read: splits them into frames, turns encoder
  /// frames into samples, reports bad frames. One caller at a time: the reader thread, or the
  /// owner of a backend made by withoutPort().
  void receive(const char* data, std::size_t size);

  /// Whether the port is open now (never for a backend made by withoutPort()): the state that
  /// status() prints for the diagnostics, as a value a caller can test without parsing text.
  bool connected() const { return connected_; }
  std::uint64_t badFrames() const { return bad_frames_; }
  std::uint64_t goodFrames() const { return good_frames_; }

private:
  SerialMotorBackend(const SerialBackendParams& params, Clock clock, Logger log, bool start_reader);
  void run();
  bool open();
  void closePort(const std::string& why);
  void handle(const serial_protocol::Frame& frame);
  void reportBadFrames();

  SerialBackendParams params_;
  Clock clock_;
  Logger log_;
  double radians_per_tick_;

  std::unique_ptr<SerialPort> port_;  ///< Replaced only by the reader thread, under port_mutex_
  mutable std::mutex port_mutex_;
  serial_protocol::FrameReader reader_;
  std::vector<serial_protocol::Frame> frames_;  ///< Frames of the last receive()
  std::uint32_t sequence_ = 0;

  // Reader-thread state
  serial_protocol::EncoderPlausibility plausibility_;
  std::uint64_t implausible_ = 0;
  std::uint64_t reported_implausible_ = 0;
  double last_implausible_report_ = -1e9;
  serial_protocol::EncoderFrame previous_;
  std::uint32_t board_status_ = 0;
  std::uint64_t reported_bad_ = 0;
  double last_bad_report_ = -1e9;
  bool open_failure_reported_ = false;

  mutable std::mutex samples_mutex_;
  std::vector<EncoderSample> pending_;

  /// Board clock minus the host's steady clock [s], from the latest accepted ENC frame; NaN
  /// until one arrived. Stamps the expiry of each CMD in board time.
  std::atomic<double> board_clock_offset_{std::numeric_limits<double>::quiet_NaN()};

  std::atomic<bool> stop_{false};
  std::atomic<bool> connected_{false};
  std::atomic<std::uint64_t> good_frames_{0};
  std::atomic<std::uint64_t> bad_frames_{0};
  std::atomic<std::uint64_t> connects_{0};
  std::thread thread_;
};

}  // namespace diff_drive_nav
