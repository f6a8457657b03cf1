/// \file
/// The line protocol between the motor driver and a motor-controller board
/// (docs/serial_protocol.md): NMEA-like ASCII frames "$TYPE,field,...*HH\n" with an XOR
/// checksum. Pure functions on strings plus a byte-stream reader that counts and drops every
/// bad line; nothing here touches a port.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace diff_drive_nav
{
namespace serial_protocol
{
/// Longest line accepted, without the line end; longer ones are garbage.
constexpr std::size_t kMaxLineLength = 80;

/// Board -> host: encoder counts.
struct EncoderFrame
{
  std::uint64_t time_us = 0;     ///< Board clock when the counts were latched [us]
  std::int64_t right_ticks = 0;  ///< Right wheel count, positive forward [ticks]
  std::int64_t left_ticks = 0;   ///< Left wheel count, positive forward [ticks]
};

/// Board -> host: liveness and status, sent at a low rate.
struct HeartbeatFrame
{
  std::uint64_t time_us = 0;  ///< Board clock [us]
  std::uint32_t status = 0;   ///< Status bits (docs/serial_protocol.md), 0 = all well
};

/// Host -> board: motor voltages.
struct CommandFrame
{
  std::uint32_t sequence = 0;  ///< Increments with every command (wraps)
  double right = 0.0;          ///< Right motor [V], finite
  double left = 0.0;           ///< Left motor [V], finite
  /// Board time after which the command is stale and the board drops it unapplied [us];
  /// 0 = none (the field is then not sent: the three-field CMD of the first protocol version).
  std::uint64_t expires_us = 0;
};

/// Which frame a line held.
enum class FrameType
{
  kEncoder,
  kHeartbeat,
  kCommand,
};

/// One parsed frame; only the member of its type is meaningful.
struct Frame
{
  FrameType type = FrameType::kEncoder;
  EncoderFrame encoder;
  HeartbeatFrame heartbeat;
  CommandFrame command;
};

/// Why a line was rejected.
enum class ParseError
{
  kNone,         ///< A good frame
  kFraming,      ///< No leading '$', no '*HH' trailer, or a character outside printable ASCII
  kTooLong,      ///< Longer than kMaxLineLength
  kChecksum,     ///< The checksum does not match
  kUnknownType,  ///< A well-formed frame of a type this side does not know
  kFields,       ///< Wrong number of fields or a field that is not a valid number
};

/// Short name of an error, for logs.
const char* toString(ParseError error);

/// XOR of the payload's bytes (the characters between '$' and '*').
std::uint8_t checksum(const std::string& payload);

/// "$<payload>*HH\n" with the checksum in two upper-case hex digits.
std::string frameLine(const std::string& payload);

std::string encode(const EncoderFrame& frame);
std::string encode(const HeartbeatFrame& frame);
/// Voltages with millivolt resolution. Non-finite voltages are sent as 0. expires_us is sent
/// as a fourth field when it is not 0.
std::string encode(const CommandFrame& frame);

/// Parses one line (with or without its trailing "\r\n" / "\n").
/// \param line   The received line
/// \param frame  Set when the result is kNone
ParseError parseLine(const std::string& line, Frame& frame);

/// Refuses encoder frames no wheel can produce: a count that moved faster than
/// the fastest plausible wheel speed since the last accepted frame, or a "restart" (board clock
/// going back) whose counts are larger than the board could have counted since it restarted.
/// One correctly checksummed frame with +1e9 ticks would otherwise be a 76 km odometry jump
/// and a wheel speed that drives the PI loops into saturation.
class EncoderPlausibility
{
public:
  /// Counts within this many ticks of the limit are accepted (latch jitter, quantisation).
  static constexpr double kSlackTicks = 8.0;
  /// After this many refusals in a row the next frame is taken as a new reference (counted as
  /// a restart: no odometry step), so a board whose counts really jumped is not refused for
  /// good. Until then the driver's encoder timeout holds the motors at 0 V.
  static constexpr int kMaxRefusedInARow = 50;

  enum class Verdict
  {
    kFirst,      ///< The first frame: taken as the reference
    kAccepted,   ///< Plausible against the reference; it becomes the new reference
    kRestarted,  ///< The board clock went back with plausible counts: a board restart
    kRefused,    ///< Implausible: dropped, the reference stays
  };

  /// \param max_ticks_per_second  Fastest plausible count rate of either wheel [ticks/s], > 0
  explicit EncoderPlausibility(double max_ticks_per_second);

  /// Checks a frame against the last accepted one.
  /// \param why  Set to the reason when the verdict is kRefused
  Verdict check(const EncoderFrame& frame, std::string& why);
  /// The frame accepted last (valid after a verdict other than kRefused).
  const EncoderFrame& reference() const { return reference_; }
  /// Forgets the reference (after the link was reopened).
  void clear()
  {
    has_reference_ = false;
    refused_in_a_row_ = 0;
  }

private:
  double max_ticks_per_second_;
  bool has_reference_ = false;
  EncoderFrame reference_;
  int refused_in_a_row_ = 0;
};

/// Splits a byte stream into lines and parses them. Garbage of any kind (bytes between frames,
/// corrupted or truncated lines, over-long runs without a line end) is counted and dropped.
class FrameReader
{
public:
  /// Feeds received bytes; every good frame completed by them is appended to frames.
  void feed(const char* data, std::size_t size, std::vector<Frame>& frames);

  /// Drops a partly received line (after the link was reopened).
  void clear()
  {
    line_.clear();
    overflow_ = false;
  }

  std::uint64_t goodFrames() const { return good_; }
  std::uint64_t badFrames() const { return bad_; }
  ParseError lastError() const { return last_error_; }

private:
  void finishLine(std::vector<Frame>& frames);

  std::string line_;
  bool overflow_ = false;
  std::uint64_t good_ = 0;
  std::uint64_t bad_ = 0;
  ParseError last_error_ = ParseError::kNone;
};

}  // namespace serial_protocol
}  // namespace diff_drive_nav
