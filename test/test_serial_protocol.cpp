#include <gtest/gtest.h>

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

}  // namespace
}  // namespace serial_protocol
}  // namespace diff_drive_nav
