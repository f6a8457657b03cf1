#include "diff_drive_nav/core/serial_protocol.h"

#include <cerrno>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "diff_drive_nav/core/validation.h"

namespace diff_drive_nav
{
namespace serial_protocol
{
namespace
{
bool isDigit(char c)
{
  return c >= '0' && c <= '9';
}

/// Strict decimal integer: an optional '-' (when allowed) and 1..19 digits, nothing else.
bool parseInteger(const std::string& text, bool allow_sign, long long& value)
{
  std::size_t begin = 0;
  if (allow_sign && !text.empty() && text[0] == '-')
    begin = 1;
  const std::size_t digits = text.size() - begin;
  if (digits == 0 || digits > 18)  // 18 digits always fit, so no overflow check is needed
    return false;
  for (std::size_t i = begin; i < text.size(); ++i)
    if (!isDigit(text[i]))
      return false;
  value = std::strtoll(text.c_str(), nullptr, 10);
  return true;
}

/// Strict decimal fraction: [-]digits[.digits], no exponent, no inf/nan, no spaces.
bool parseDecimal(const std::string& text, double& value)
{
  std::size_t i = (!text.empty() && text[0] == '-') ? 1 : 0;
  std::size_t integer_digits = 0, fraction_digits = 0;
  while (i < text.size() && isDigit(text[i]))
    ++i, ++integer_digits;
  if (i < text.size() && text[i] == '.')
  {
    ++i;
    while (i < text.size() && isDigit(text[i]))
      ++i, ++fraction_digits;
    if (fraction_digits == 0)
      return false;
  }
  if (i != text.size() || integer_digits == 0 || integer_digits > 9 || fraction_digits > 9)
    return false;
  value = std::strtod(text.c_str(), nullptr);
  return std::isfinite(value);
}

int hexValue(char c)
{
  if (c >= '0' && c <= '9')
    return c - '0';
  if (c >= 'A' && c <= 'F')
    return c - 'A' + 10;
  if (c >= 'a' && c <= 'f')
    return c - 'a' + 10;
  return -1;
}

std::vector<std::string> splitFields(const std::string& payload)
{
  std::vector<std::string> fields(1);
  for (const char c : payload)
  {
    if (c == ',')
      fields.emplace_back();
    else
      fields.back().push_back(c);
  }
  return fields;
}

ParseError parseFields(const std::vector<std::string>& fields, Frame& frame)
{
  const std::string& type = fields[0];
  long long a = 0, b = 0, c = 0;
  if (type == "ENC")
  {
    if (fields.size() != 4 || !parseInteger(fields[1], false, a) ||
        !parseInteger(fields[2], true, b) || !parseInteger(fields[3], true, c))
      return ParseError::kFields;
    frame.type = FrameType::kEncoder;
    frame.encoder = {static_cast<std::uint64_t>(a), b, c};
    return ParseError::kNone;
  }
  if (type == "HB")
  {
    if (fields.size() != 3 || !parseInteger(fields[1], false, a) ||
        !parseInteger(fields[2], false, b) || b > 0xFFFFFFFFLL)
      return ParseError::kFields;
    frame.type = FrameType::kHeartbeat;
    frame.heartbeat = {static_cast<std::uint64_t>(a), static_cast<std::uint32_t>(b)};
    return ParseError::kNone;
  }
  if (type == "CMD")
  {
    double right = 0.0, left = 0.0;
    long long expires = 0;
    if ((fields.size() != 4 && fields.size() != 5) || !parseInteger(fields[1], false, a) ||
        a > 0xFFFFFFFFLL || !parseDecimal(fields[2], right) || !parseDecimal(fields[3], left) ||
        (fields.size() == 5 && !parseInteger(fields[4], false, expires)))
      return ParseError::kFields;
    frame.type = FrameType::kCommand;
    frame.command = {static_cast<std::uint32_t>(a), right, left,
                     static_cast<std::uint64_t>(expires)};
    return ParseError::kNone;
  }
  return ParseError::kUnknownType;
}
}  // namespace

const char* toString(ParseError error)
{
  switch (error)
  {
    case ParseError::kNone:
      return "none";
    case ParseError::kFraming:
      return "framing";
    case ParseError::kTooLong:
      return "too long";
    case ParseError::kChecksum:
      return "checksum";
    case ParseError::kUnknownType:
      return "unknown type";
    case ParseError::kFields:
      return "fields";
  }
  return "?";
}

std::uint8_t checksum(const std::string& payload)
{
  std::uint8_t sum = 0;
  for (const char c : payload)
    sum ^= static_cast<std::uint8_t>(c);
  return sum;
}

std::string frameLine(const std::string& payload)
{
  char trailer[8];
  std::snprintf(trailer, sizeof(trailer), "*%02X\n", checksum(payload));
  return "$" + payload + trailer;
}

std::string encode(const EncoderFrame& frame)
{
  char payload[kMaxLineLength];
  std::snprintf(payload, sizeof(payload), "ENC,%" PRIu64 ",%" PRId64 ",%" PRId64, frame.time_us,
                frame.right_ticks, frame.left_ticks);
  return frameLine(payload);
}

std::string encode(const HeartbeatFrame& frame)
{
  char payload[kMaxLineLength];
  std::snprintf(payload, sizeof(payload), "HB,%" PRIu64 ",%" PRIu32, frame.time_us, frame.status);
  return frameLine(payload);
}

std::string encode(const CommandFrame& frame)
{
  // Millivolts; the decimal field takes at most 9 integer digits, far above any supply.
  const auto volts = [](double value) { return std::isfinite(value) ? value : 0.0; };
  char payload[kMaxLineLength];
  if (frame.expires_us == 0)
    std::snprintf(payload, sizeof(payload), "CMD,%" PRIu32 ",%.3f,%.3f", frame.sequence,
                  volts(frame.right), volts(frame.left));
  else
    std::snprintf(payload, sizeof(payload), "CMD,%" PRIu32 ",%.3f,%.3f,%" PRIu64, frame.sequence,
                  volts(frame.right), volts(frame.left), frame.expires_us);
  return frameLine(payload);
}

EncoderPlausibility::EncoderPlausibility(double max_ticks_per_second)
    : max_ticks_per_second_(max_ticks_per_second)
{
  requirePositive("max_ticks_per_second", max_ticks_per_second);
}

EncoderPlausibility::Verdict EncoderPlausibility::check(const EncoderFrame& frame, std::string& why)
{
  Verdict verdict = Verdict::kRefused;
  if (!has_reference_ || refused_in_a_row_ >= kMaxRefusedInARow)
  {
    verdict = has_reference_ ? Verdict::kRestarted : Verdict::kFirst;
  }
  else
  {
    // Differences in double: int64 counts of a hostile frame may differ by more than 2^63.
    const bool forward = frame.time_us > reference_.time_us;
    const double seconds =
        1e-6 * static_cast<double>(forward ? frame.time_us - reference_.time_us : frame.time_us);
    const double right = forward ? static_cast<double>(frame.right_ticks) -
                                       static_cast<double>(reference_.right_ticks)
                                 : static_cast<double>(frame.right_ticks);
    const double left =
        forward ? static_cast<double>(frame.left_ticks) - static_cast<double>(reference_.left_ticks)
                : static_cast<double>(frame.left_ticks);
    const double limit = max_ticks_per_second_ * seconds + kSlackTicks;
    if (std::abs(right) <= limit && std::abs(left) <= limit)
    {
      verdict = forward ? Verdict::kAccepted : Verdict::kRestarted;
    }
    else
    {
      std::ostringstream text;
      text << "implausible encoder frame dropped: " << (forward ? "" : "board clock went back, ")
           << "counts " << (forward ? "moved " : "since the restart ") << right << " / " << left
           << " ticks (right / left) in " << seconds << " s, more than the " << limit
           << " the wheels can turn";
      why = text.str();
      ++refused_in_a_row_;
      return Verdict::kRefused;
    }
  }
  has_reference_ = true;
  reference_ = frame;
  refused_in_a_row_ = 0;
  return verdict;
}

ParseError parseLine(const std::string& line, Frame& frame)
{
  std::size_t end = line.size();
  while (end > 0 && (line[end - 1] == '\n' || line[end - 1] == '\r'))
    --end;
  if (end > kMaxLineLength)
    return ParseError::kTooLong;
  // "$" + at least one payload character + "*HH"
  if (end < 5 || line[0] != '$' || line[end - 3] != '*')
    return ParseError::kFraming;
  const std::string payload = line.substr(1, end - 4);
  for (const char c : payload)
    if (c < 0x20 || c > 0x7E || c == '$' || c == '*')
      return ParseError::kFraming;
  const int high = hexValue(line[end - 2]);
  const int low = hexValue(line[end - 1]);
  if (high < 0 || low < 0)
    return ParseError::kFraming;
  if (checksum(payload) != static_cast<std::uint8_t>(high * 16 + low))
    return ParseError::kChecksum;
  return parseFields(splitFields(payload), frame);
}

void FrameReader::feed(const char* data, std::size_t size, std::vector<Frame>& frames)
{
  for (std::size_t i = 0; i < size; ++i)
  {
    const char c = data[i];
    if (c == '\n')
    {
      finishLine(frames);
      continue;
    }
    if (c == '$' && (!line_.empty() || overflow_))
      finishLine(frames);  // a frame start inside a line: what came before it is garbage
    if (overflow_)
      continue;
    line_.push_back(c);
    if (line_.size() > kMaxLineLength + 1)  // + 1: a '\r' before the '\n' is allowed
    {
      overflow_ = true;
      line_.clear();
    }
  }
}

void FrameReader::finishLine(std::vector<Frame>& frames)
{
  if (overflow_)
  {
    overflow_ = false;
    ++bad_;
    last_error_ = ParseError::kTooLong;
    return;
  }
  if (line_.empty() || line_ == "\r")
  {
    line_.clear();
    return;  // an empty line is no frame, and no error either
  }
  Frame frame;
  const ParseError error = parseLine(line_, frame);
  line_.clear();
  if (error == ParseError::kNone)
  {
    ++good_;
    frames.push_back(frame);
  }
  else
  {
    ++bad_;
    last_error_ = error;
  }
}

}  // namespace serial_protocol
}  // namespace diff_drive_nav
