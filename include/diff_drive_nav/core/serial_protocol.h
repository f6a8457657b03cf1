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
/// Voltages with millivolt resolution. Non-finite voltages are sent as 0.
std::string encode(const CommandFrame& frame);

/// Parses one line (with or without its trailing "\r\n" / "\n").
/// \param line   The received line
/// \param frame  Set when the result is kNone
ParseError parseLine(const std::string& line, Frame& frame);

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
