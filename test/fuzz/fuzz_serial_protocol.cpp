// Fuzz harness: the serial line protocol (core/serial_protocol.h). Input: received bytes.
// Checks, besides the sanitizers:
// - parseLine on the whole input returns one of its errors or a frame;
// - FrameReader gives the same frames and counts whether the bytes come at once or one by one;
// - every good ENC / HB frame encodes back to a line that parses to the same values, and a good
//   CMD frame to the same sequence and voltages to the millivolt.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "diff_drive_nav/core/serial_protocol.h"

using namespace diff_drive_nav::serial_protocol;

namespace
{
bool sameFrame(const Frame& a, const Frame& b)
{
  if (a.type != b.type)
    return false;
  switch (a.type)
  {
    case FrameType::kEncoder:
      return a.encoder.time_us == b.encoder.time_us &&
             a.encoder.right_ticks == b.encoder.right_ticks &&
             a.encoder.left_ticks == b.encoder.left_ticks;
    case FrameType::kHeartbeat:
      return a.heartbeat.time_us == b.heartbeat.time_us && a.heartbeat.status == b.heartbeat.status;
    case FrameType::kCommand:
      return a.command.sequence == b.command.sequence && a.command.right == b.command.right &&
             a.command.left == b.command.left;
  }
  return false;
}

void checkRoundTrip(const Frame& frame)
{
  Frame again;
  switch (frame.type)
  {
    case FrameType::kEncoder:
      if (parseLine(encode(frame.encoder), again) != ParseError::kNone || !sameFrame(frame, again))
        std::abort();
      break;
    case FrameType::kHeartbeat:
      if (parseLine(encode(frame.heartbeat), again) != ParseError::kNone ||
          !sameFrame(frame, again))
        std::abort();
      break;
    case FrameType::kCommand:
      // encode() writes millivolts with at most 9 integer digits: voltages of any real supply.
      if (std::abs(frame.command.right) >= 1e6 || std::abs(frame.command.left) >= 1e6)
        break;
      if (parseLine(encode(frame.command), again) != ParseError::kNone ||
          again.type != FrameType::kCommand || again.command.sequence != frame.command.sequence ||
          std::abs(again.command.right - frame.command.right) > 0.0005 + 1e-9 ||
          std::abs(again.command.left - frame.command.left) > 0.0005 + 1e-9)
        std::abort();
      break;
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  const char* bytes = reinterpret_cast<const char*>(data);
  Frame frame;
  const ParseError error = parseLine(std::string(bytes, size), frame);
  if (error == ParseError::kNone)
    checkRoundTrip(frame);
  else if (toString(error)[0] == '?')
    std::abort();

  FrameReader at_once, one_by_one;
  std::vector<Frame> frames_at_once, frames_one_by_one;
  at_once.feed(bytes, size, frames_at_once);
  for (std::size_t i = 0; i < size; ++i)
    one_by_one.feed(bytes + i, 1, frames_one_by_one);
  if (frames_at_once.size() != frames_one_by_one.size() ||
      at_once.goodFrames() != one_by_one.goodFrames() ||
      at_once.badFrames() != one_by_one.badFrames() ||
      at_once.goodFrames() != frames_at_once.size())
    std::abort();
  for (std::size_t i = 0; i < frames_at_once.size(); ++i)
  {
    if (!sameFrame(frames_at_once[i], frames_one_by_one[i]))
      std::abort();
    checkRoundTrip(frames_at_once[i]);
  }
  return 0;
}
