#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "diff_drive_nav/core/serial_protocol.h"

namespace diff_drive_nav
{
namespace serial_protocol
{
namespace
{
std::vector<Frame> feedAll(FrameReader& reader, const std::string& bytes)
{
  std::vector<Frame> frames;
  reader.feed(bytes.data(), bytes.size(), frames);
  return frames;
}

TEST(SerialProtocol, KnownLinesAndChecksums)
{
  // Checksums computed by hand: XOR of the characters between '$' and '*'.
  EXPECT_EQ(encode(HeartbeatFrame{0, 0}), "$HB,0,0*0A\n");
  EXPECT_EQ(encode(EncoderFrame{1000, 5, -7}), "$ENC,1000,5,-7*4A\n");
  EXPECT_EQ(encode(CommandFrame{3, 1.5, -2.25}), "$CMD,3,1.500,-2.250*79\n");
}

TEST(SerialProtocol, RoundTripsEveryFrameType)
{
  Frame frame;
  ASSERT_EQ(parseLine(encode(EncoderFrame{123456789012ULL, -9876543210LL, 42}), frame),
            ParseError::kNone);
  EXPECT_EQ(frame.type, FrameType::kEncoder);
  EXPECT_EQ(frame.encoder.time_us, 123456789012ULL);
  EXPECT_EQ(frame.encoder.right_ticks, -9876543210LL);
  EXPECT_EQ(frame.encoder.left_ticks, 42);

  ASSERT_EQ(parseLine(encode(HeartbeatFrame{77, 5}), frame), ParseError::kNone);
  EXPECT_EQ(frame.type, FrameType::kHeartbeat);
  EXPECT_EQ(frame.heartbeat.time_us, 77u);
  EXPECT_EQ(frame.heartbeat.status, 5u);

  ASSERT_EQ(parseLine(encode(CommandFrame{4000000000u, -11.9996, 0.25}), frame), ParseError::kNone);
  EXPECT_EQ(frame.type, FrameType::kCommand);
  EXPECT_EQ(frame.command.sequence, 4000000000u);
  EXPECT_NEAR(frame.command.right, -12.0, 1e-9);  // millivolt resolution
  EXPECT_NEAR(frame.command.left, 0.25, 1e-9);
}

TEST(SerialProtocol, AcceptsCrLfAndLowerCaseHex)
{
  Frame frame;
  EXPECT_EQ(parseLine("$ENC,1000,5,-7*4a\r\n", frame), ParseError::kNone);
  EXPECT_EQ(parseLine("$ENC,1000,5,-7*4A", frame), ParseError::kNone);
}

TEST(SerialProtocol, RejectsCorruptedLines)
{
  Frame frame;
  EXPECT_EQ(parseLine("$ENC,1000,5,-8*4A", frame), ParseError::kChecksum);  // a flipped digit
  EXPECT_EQ(parseLine("$ENC,1000,5,-7*4B", frame), ParseError::kChecksum);
  EXPECT_EQ(parseLine("ENC,1000,5,-7*4A", frame), ParseError::kFraming);   // no '$'
  EXPECT_EQ(parseLine("$ENC,1000,5,-7*4", frame), ParseError::kFraming);   // truncated
  EXPECT_EQ(parseLine("$ENC,1000,5,-7", frame), ParseError::kFraming);     // no checksum
  EXPECT_EQ(parseLine("$ENC,1000,5,-7*G1", frame), ParseError::kFraming);  // not hex
  EXPECT_EQ(parseLine("$", frame), ParseError::kFraming);
  EXPECT_EQ(parseLine("", frame), ParseError::kFraming);
  EXPECT_EQ(parseLine(std::string("$EN\x01,1*00"), frame), ParseError::kFraming);
  EXPECT_EQ(parseLine("$" + std::string(100, 'A') + "*00", frame), ParseError::kTooLong);
}

TEST(SerialProtocol, RejectsBadFieldsWithAGoodChecksum)
{
  Frame frame;
  EXPECT_EQ(parseLine(frameLine("ENC,1000,5"), frame), ParseError::kFields);       // truncated
  EXPECT_EQ(parseLine(frameLine("ENC,1000,5,-7,9"), frame), ParseError::kFields);  // extra
  EXPECT_EQ(parseLine(frameLine("ENC,-1000,5,7"), frame), ParseError::kFields);    // t < 0
  EXPECT_EQ(parseLine(frameLine("ENC,10a0,5,7"), frame), ParseError::kFields);
  EXPECT_EQ(parseLine(frameLine("ENC,1000,,7"), frame), ParseError::kFields);
  EXPECT_EQ(parseLine(frameLine("ENC,1000, 5,7"), frame), ParseError::kFields);
  EXPECT_EQ(parseLine(frameLine("ENC,1000,9999999999999999999,7"), frame), ParseError::kFields);
  EXPECT_EQ(parseLine(frameLine("CMD,1,nan,0.0"), frame), ParseError::kFields);
  EXPECT_EQ(parseLine(frameLine("CMD,1,inf,0.0"), frame), ParseError::kFields);
  EXPECT_EQ(parseLine(frameLine("CMD,1,1e3,0.0"), frame), ParseError::kFields);
  EXPECT_EQ(parseLine(frameLine("CMD,1,1.,0.0"), frame), ParseError::kFields);
  EXPECT_EQ(parseLine(frameLine("HB,1,4294967296"), frame), ParseError::kFields);  // > 32 bit
  EXPECT_EQ(parseLine(frameLine("XYZ,1,2"), frame), ParseError::kUnknownType);
}

TEST(SerialProtocol, NonFiniteCommandsAreSentAsZero)
{
  Frame frame;
  ASSERT_EQ(parseLine(encode(CommandFrame{1, NAN, INFINITY}), frame), ParseError::kNone);
  EXPECT_EQ(frame.command.right, 0.0);
  EXPECT_EQ(frame.command.left, 0.0);
}

TEST(FrameReader, ReassemblesFramesSplitAcrossReads)
{
  FrameReader reader;
  const std::string line = encode(EncoderFrame{1, 2, 3}) + encode(HeartbeatFrame{4, 0});
  std::vector<Frame> frames;
  for (const char c : line)  // one byte per read
    reader.feed(&c, 1, frames);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0].encoder.left_ticks, 3);
  EXPECT_EQ(frames[1].type, FrameType::kHeartbeat);
  EXPECT_EQ(reader.badFrames(), 0u);
  EXPECT_EQ(reader.goodFrames(), 2u);
}

TEST(FrameReader, CountsAndDropsGarbageAndResynchronises)
{
  FrameReader reader;
  const std::string good = encode(EncoderFrame{10, 20, 30});
  std::string stream;
  stream += "hello garbage\n";                       // 1 bad: no frame at all
  stream += "$ENC,10,20,31*4B\n";                    // 2 bad: checksum
  stream += good.substr(0, good.size() / 2) + "\n";  // 3 bad: truncated
  stream += "xx" + good;                             // 4 bad: "xx", then the frame
  stream += "\n\r\n";                                // empty lines: no frame, no error
  stream += std::string(500, 'Z') + "\n";            // 5 bad: over-long
  stream += good;
  const std::vector<Frame> frames = feedAll(reader, stream);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0].encoder.right_ticks, 20);
  EXPECT_EQ(frames[1].encoder.left_ticks, 30);
  EXPECT_EQ(reader.badFrames(), 5u);
  EXPECT_EQ(reader.goodFrames(), 2u);
}

TEST(FrameReader, RandomBytesNeverCrashAndFramesAroundThemSurvive)
{
  std::mt19937 random(7);
  std::uniform_int_distribution<int> byte(0, 255);
  FrameReader reader;
  std::size_t expected = 0, received = 0;
  for (int round = 0; round < 200; ++round)
  {
    std::string noise(static_cast<std::size_t>(byte(random)), '\0');
    for (char& c : noise)
      c = static_cast<char>(byte(random));
    // Noise, then a line end so the next frame starts clean, then one good frame.
    const std::string bytes =
        noise + "\n" + encode(EncoderFrame{static_cast<std::uint64_t>(round), round, -round});
    std::vector<Frame> frames;
    reader.feed(bytes.data(), bytes.size(), frames);
    ++expected;
    for (const Frame& frame : frames)
      if (frame.type == FrameType::kEncoder && frame.encoder.right_ticks == round)
        ++received;
  }
  EXPECT_EQ(received, expected);
  EXPECT_GT(reader.badFrames(), 0u);
}

TEST(SerialProtocol, CommandCarriesItsExpiryWhenSet)
{
  Frame frame;
  ASSERT_EQ(parseLine(encode(CommandFrame{7, 1.0, -1.0, 123456789012345ULL}), frame),
            ParseError::kNone);
  EXPECT_EQ(frame.command.expires_us, 123456789012345ULL);
  EXPECT_EQ(encode(CommandFrame{3, 1.5, -2.25, 0}), "$CMD,3,1.500,-2.250*79\n");  // as before
  ASSERT_EQ(parseLine("$CMD,3,1.500,-2.250*79", frame), ParseError::kNone);
  EXPECT_EQ(frame.command.expires_us, 0u);
  EXPECT_EQ(parseLine(frameLine("CMD,3,1.5,-2.25,-4"), frame), ParseError::kFields);
}

// 4096 ticks per revolution, 15 rad/s with margin 2: 19557 ticks/s.
constexpr double kMaxTicksPerSecond = 2.0 * 15.0 * 4096.0 / (2.0 * M_PI);

/// +1e9 ticks in one well-formed frame, or with the board clock going back.
TEST(EncoderPlausibility, RefusesCountsFasterThanTheWheelsAndKeepsTheReference)
{
  EncoderPlausibility check(kMaxTicksPerSecond);
  std::string why;
  using Verdict = EncoderPlausibility::Verdict;
  EXPECT_EQ(check.check({1000000, 500, -500}, why), Verdict::kFirst);
  EXPECT_EQ(check.check({1010000, 600, -600}, why), Verdict::kAccepted);  // 10 ms at 10000/s
  EXPECT_EQ(check.check({1020000, 600 + 1000000000LL, -600}, why), Verdict::kRefused);
  EXPECT_NE(why.find("implausible"), std::string::npos) << why;
  EXPECT_EQ(check.reference().right_ticks, 600);  // the reference stays
  // The next good frame is judged against it: 20 ms since, fine.
  EXPECT_EQ(check.check({1030000, 700, -700}, why), Verdict::kAccepted);
  // Just above the limit over 10 ms (195.6 + 8 slack ticks) is refused, just below accepted.
  EXPECT_EQ(check.check({1040000, 700 + 205, -700}, why), Verdict::kRefused);
  EXPECT_EQ(check.check({1040000, 700 + 203, -700}, why), Verdict::kAccepted);
  // Extremes of int64 do not overflow the check.
  EXPECT_EQ(check.check({1050000, INT64_MAX, INT64_MIN}, why), Verdict::kRefused);
}

TEST(EncoderPlausibility, ABoardRestartIsBelievedOnlyWithCountsItCouldHaveMade)
{
  EncoderPlausibility check(kMaxTicksPerSecond);
  std::string why;
  using Verdict = EncoderPlausibility::Verdict;
  ASSERT_EQ(check.check({50000000, 800000, 800000}, why), Verdict::kFirst);
  // Clock back by 5 s with +1e9 ticks: no restart, refused.
  EXPECT_EQ(check.check({45000000, 1000800000LL, 1000800000LL}, why), Verdict::kRefused);
  EXPECT_NE(why.find("clock went back"), std::string::npos) << why;
  // A real restart: the clock and the counts start again from about zero.
  EXPECT_EQ(check.check({20000, 3, -2}, why), Verdict::kRestarted);
  EXPECT_EQ(check.check({30000, 100, 90}, why), Verdict::kAccepted);
}

TEST(EncoderPlausibility, CountsRefusedForLongAreTakenAfreshAsAReference)
{
  EncoderPlausibility check(kMaxTicksPerSecond);
  std::string why;
  using Verdict = EncoderPlausibility::Verdict;
  ASSERT_EQ(check.check({1000000, 0, 0}, why), Verdict::kFirst);
  std::uint64_t t = 1000000;
  for (int i = 0; i < EncoderPlausibility::kMaxRefusedInARow; ++i)
    EXPECT_EQ(check.check({t += 10000, 5000000, 5000000}, why), Verdict::kRefused);
  EXPECT_EQ(check.check({t += 10000, 5000000, 5000000}, why), Verdict::kRestarted);
  EXPECT_EQ(check.check({t += 10000, 5000100, 5000100}, why), Verdict::kAccepted);
}

}  // namespace
}  // namespace serial_protocol
}  // namespace diff_drive_nav
