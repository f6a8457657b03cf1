#include "diff_drive_nav/io/serial_motor_backend.h"

#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "diff_drive_nav/core/validation.h"

namespace diff_drive_nav
{
namespace
{
constexpr double kTwoPi = 6.283185307179586476925286766559;
constexpr int kReadTimeoutMs = 20;             ///< Poll period of the reader thread
constexpr std::size_t kMaxPending = 100;       ///< Samples kept between two control steps
constexpr double kBadFrameReportPeriod = 1.0;  ///< At most one bad-frame warning per period [s]

std::string seconds(double value)
{
  std::ostringstream text;
  text << value << " s";
  return text.str();
}

/// The host clock the board clock is mapped to: monotonic, whatever ROS time does [s].
double steadySeconds()
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

SerialMotorBackend::SerialMotorBackend(const SerialBackendParams& params, Clock clock, Logger log)
    : SerialMotorBackend(params, std::move(clock), std::move(log), true)
{
}

std::unique_ptr<SerialMotorBackend> SerialMotorBackend::withoutPort(
    const SerialBackendParams& params, Clock clock, Logger log)
{
  return std::unique_ptr<SerialMotorBackend>(
      new SerialMotorBackend(params, std::move(clock), std::move(log), false));
}

SerialMotorBackend::SerialMotorBackend(const SerialBackendParams& params, Clock clock, Logger log,
                                       bool start_reader)
    : params_(params),
      clock_(std::move(clock)),
      log_(std::move(log)),
      radians_per_tick_(kTwoPi / params.ticks_per_revolution),
      plausibility_(kEncoderSpeedMargin * params.max_wheel_speed * params.ticks_per_revolution /
                    kTwoPi)
{
  requirePositive("ticks_per_revolution", params.ticks_per_revolution);
  requirePositive("max_wheel_speed", params.max_wheel_speed);
  requirePositive("command_lifetime", params.command_lifetime);
  if (start_reader)
    thread_ = std::thread(&SerialMotorBackend::run, this);
}

SerialMotorBackend::~SerialMotorBackend()
{
  command(WheelVoltages());
  stop_ = true;
  if (thread_.joinable())
    thread_.join();
}

void SerialMotorBackend::command(const WheelVoltages& voltages)
{
  std::lock_guard<std::mutex> lock(port_mutex_);
  if (!port_)
    return;  // nothing to talk to; the board's own watchdog has stopped the motors
  serial_protocol::CommandFrame frame{sequence_++, voltages.right, voltages.left, 0};
  // Stale on the board after command_lifetime: frames that sat in a buffer while the board did
  // not read are dropped there, not applied in a burst.
  const double board_now = steadySeconds() + board_clock_offset_.load();
  if (std::isfinite(board_now) && board_now + params_.command_lifetime > 0.0)
    frame.expires_us =
        static_cast<std::uint64_t>(std::llround((board_now + params_.command_lifetime) * 1e6));
  port_->write(serial_protocol::encode(frame));
}

void SerialMotorBackend::takeSamples(std::vector<EncoderSample>& samples)
{
  std::lock_guard<std::mutex> lock(samples_mutex_);
  samples.insert(samples.end(), pending_.begin(), pending_.end());
  pending_.clear();
}

std::string SerialMotorBackend::status() const
{
  std::ostringstream text;
  text << "serial " << params_.port << ": " << (connected_ ? "connected" : "not connected") << ", "
       << good_frames_ << " good frames, " << bad_frames_ << " bad, " << connects_
       << " connections";
  return text.str();
}

void SerialMotorBackend::run()
{
  char buffer[512];
  while (!stop_)
  {
    if (!connected_ && !open())
    {
      // Wait for the next attempt in short slices, so destruction is not held up.
      const auto retry = std::chrono::steady_clock::now() +
                         std::chrono::duration<double>(params_.reconnect_period);
      while (!stop_ && std::chrono::steady_clock::now() < retry)
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      continue;
    }
    std::size_t received = 0;
    const SerialPort::ReadResult result =
        port_->read(buffer, sizeof(buffer), received, kReadTimeoutMs);
    if (result == SerialPort::ReadResult::kClosed)
    {
      closePort("the link is gone");
      continue;
    }
    if (result != SerialPort::ReadResult::kData)
      continue;
    receive(buffer, received);
  }
  closePort("");
}

void SerialMotorBackend::receive(const char* data, std::size_t size)
{
  frames_.clear();
  reader_.feed(data, size, frames_);
  for (const serial_protocol::Frame& frame : frames_)
    handle(frame);
  good_frames_ = reader_.goodFrames();
  bad_frames_ = reader_.badFrames();
  reportBadFrames();
}

bool SerialMotorBackend::open()
{
  try
  {
    auto port = std::make_unique<SerialPort>(params_.port, params_.baud);
    std::lock_guard<std::mutex> lock(port_mutex_);
    port_ = std::move(port);
  }
  catch (const std::runtime_error& error)
  {
    if (!open_failure_reported_)
      log_(LogLevel::kError, std::string("cannot open the motor board's port: ") + error.what() +
                                 "; retrying every " + seconds(params_.reconnect_period));
    open_failure_reported_ = true;
    return false;
  }
  open_failure_reported_ = false;
  reader_.clear();
  plausibility_.clear();
  connected_ = true;
  ++connects_;
  log_(LogLevel::kInfo, "connected to the motor board on " + params_.port);
  return true;
}

void SerialMotorBackend::closePort(const std::string& why)
{
  {
    std::lock_guard<std::mutex> lock(port_mutex_);
    if (!port_)
      return;
    port_.reset();
  }
  connected_ = false;
  if (!why.empty())
    log_(LogLevel::kError, "motor board on " + params_.port + ": " + why + "; reconnecting");
}

void SerialMotorBackend::handle(const serial_protocol::Frame& frame)
{
  using serial_protocol::FrameType;
  if (frame.type == FrameType::kHeartbeat)
  {
    if (frame.heartbeat.status != board_status_)
    {
      std::ostringstream text;
      text << "motor board status 0x" << std::hex << frame.heartbeat.status;
      log_(frame.heartbeat.status == 0 ? LogLevel::kInfo : LogLevel::kWarn, text.str());
      board_status_ = frame.heartbeat.status;
    }
    return;
  }
  if (frame.type != FrameType::kEncoder)
    return;  // a board does not send commands; ignore an echo
  const serial_protocol::EncoderFrame& encoder = frame.encoder;
  using Verdict = serial_protocol::EncoderPlausibility::Verdict;
  std::string why;
  const Verdict verdict = plausibility_.check(encoder, why);
  if (verdict == Verdict::kRefused)
  {
    ++implausible_;
    const double now = clock_();
    if (now - last_implausible_report_ >= kBadFrameReportPeriod)
    {
      log_(LogLevel::kWarn, why + " (" + std::to_string(implausible_ - reported_implausible_) +
                                " such frame(s), " + std::to_string(implausible_) + " in all)");
      reported_implausible_ = implausible_;
      last_implausible_report_ = now;
    }
    return;
  }
  board_clock_offset_ = 1e-6 * static_cast<double>(encoder.time_us) - steadySeconds();
  EncoderSample sample;
  sample.stamp = clock_();
  sample.position = {encoder.right_ticks * radians_per_tick_,
                     encoder.left_ticks * radians_per_tick_};
  if (verdict == Verdict::kAccepted)
  {
    // Speeds from the count differences over the board's own clock (no host jitter).
    const double dt = static_cast<double>(encoder.time_us - previous_.time_us) * 1e-6;
    sample.velocity = {(encoder.right_ticks - previous_.right_ticks) * radians_per_tick_ / dt,
                       (encoder.left_ticks - previous_.left_ticks) * radians_per_tick_ / dt};
  }
  else if (verdict == Verdict::kRestarted)
  {
    // The board clock went back: the board restarted, and its counts with it (or its counts
    // were refused for too long: taken afresh as the reference).
    sample.restarted = true;
    log_(LogLevel::kWarn,
         "motor board clock went back or its counts jumped: board restarted, "
         "odometry re-referenced");
  }
  previous_ = encoder;
  std::lock_guard<std::mutex> lock(samples_mutex_);
  pending_.push_back(sample);
  if (pending_.size() > kMaxPending)
    pending_.erase(pending_.begin());
}

void SerialMotorBackend::reportBadFrames()
{
  const std::uint64_t bad = reader_.badFrames();
  if (bad == reported_bad_)
    return;
  const double now = clock_();
  if (now - last_bad_report_ < kBadFrameReportPeriod)
    return;
  log_(LogLevel::kWarn, std::to_string(bad - reported_bad_) +
                            " bad frame(s) from the motor board "
                            "dropped (last: " +
                            serial_protocol::toString(reader_.lastError()) + "), " +
                            std::to_string(bad) + " in all");
  reported_bad_ = bad;
  last_bad_report_ = now;
}

}  // namespace diff_drive_nav
