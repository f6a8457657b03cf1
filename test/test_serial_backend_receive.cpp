// The serial backend's receive path (SerialMotorBackend::receive) without a port: the bytes a
// board sends become encoder samples, garbage is counted and reported, a clock that goes back
// marks a restart. The same path the fuzz harness test/fuzz/fuzz_serial_backend.cpp drives.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "diff_drive_nav/core/serial_protocol.h"
#include "diff_drive_nav/io/serial_motor_backend.h"

namespace diff_drive_nav
{
namespace
{
constexpr double kTwoPi = 6.283185307179586476925286766559;

class SerialReceiveTest : public testing::Test
{
protected:
  SerialReceiveTest()
  {
    SerialBackendParams params;
    params.ticks_per_revolution = 1000;
    backend_ = SerialMotorBackend::withoutPort(
        params, [this] { return now_; },
        [this](LogLevel level, const std::string& text)
        {
          if (level != LogLevel::kInfo)
            warnings_.push_back(text);
        });
  }

  void receive(const std::string& bytes) { backend_->receive(bytes.data(), bytes.size()); }

  std::vector<EncoderSample> samples()
  {
    std::vector<EncoderSample> taken;
    backend_->takeSamples(taken);
    return taken;
  }

  double now_ = 5.0;
  std::vector<std::string> warnings_;
  std::unique_ptr<SerialMotorBackend> backend_;
};

TEST_F(SerialReceiveTest, EncoderFramesBecomeSamplesWithSpeedsFromTheBoardClock)
{
  using serial_protocol::EncoderFrame;
  const std::string first = serial_protocol::encode(EncoderFrame{1000000, 0, 0});
  const std::string second = serial_protocol::encode(EncoderFrame{1100000, 100, -50});
  // Split in the middle of the second frame: the rest completes it.
  receive(first + second.substr(0, 7));
  now_ = 5.1;
  receive(second.substr(7));
  const std::vector<EncoderSample> taken = samples();
  ASSERT_EQ(taken.size(), 2u);
  EXPECT_EQ(taken[0].stamp, 5.0);
  EXPECT_EQ(taken[1].stamp, 5.1);
  // 100 ticks of 1000 per revolution in 0.1 s of board time.
  EXPECT_NEAR(taken[1].position.right, 0.1 * kTwoPi, 1e-12);
  EXPECT_NEAR(taken[1].velocity.right, kTwoPi, 1e-9);
  EXPECT_NEAR(taken[1].velocity.left, -0.5 * kTwoPi, 1e-9);
  EXPECT_FALSE(taken[1].restarted);
  EXPECT_EQ(backend_->goodFrames(), 2u);
  EXPECT_EQ(backend_->badFrames(), 0u);
  EXPECT_TRUE(samples().empty());
}

TEST_F(SerialReceiveTest, GarbageIsCountedAndReportedAndABoardRestartIsMarked)
{
  using serial_protocol::EncoderFrame;
  receive(serial_protocol::encode(EncoderFrame{2000000, 10, 10}));
  receive("\x01\xff garbage\n$ENC,1,2,3*00\n" + std::string(200, 'x') + "\n");
  receive(serial_protocol::encode(EncoderFrame{1000, 0, 0}));
  const std::vector<EncoderSample> taken = samples();
  ASSERT_EQ(taken.size(), 2u);
  EXPECT_TRUE(taken[1].restarted);
  EXPECT_EQ(backend_->badFrames(), 3u);
  ASSERT_FALSE(warnings_.empty());
  EXPECT_NE(warnings_.front().find("bad frame(s) from the motor board dropped"), std::string::npos)
      << warnings_.front();
  EXPECT_FALSE(backend_->connected());
}

/// One well-formed ENC frame with +1e9 ticks (76.7 km of odometry, both motors at
/// +-12 V) is dropped by name; the next frame is judged against the last accepted one.
TEST_F(SerialReceiveTest, ImplausibleEncoderFramesAreDroppedAndNamed)
{
  using serial_protocol::EncoderFrame;
  receive(serial_protocol::encode(EncoderFrame{1000000, 0, 0}));
  receive(serial_protocol::encode(EncoderFrame{1010000, 1000000000, 1000000000}));
  receive(serial_protocol::encode(EncoderFrame{500000, 1000000000, 1000000000}));  // clock back
  receive(serial_protocol::encode(EncoderFrame{1020000, 20, 20}));
  const std::vector<EncoderSample> taken = samples();
  ASSERT_EQ(taken.size(), 2u);
  EXPECT_FALSE(taken[1].restarted);
  EXPECT_NEAR(taken[1].velocity.right, 20.0 / 1000.0 * kTwoPi / 0.02, 1e-9);
  ASSERT_FALSE(warnings_.empty());
  EXPECT_NE(warnings_.front().find("implausible encoder frame dropped"), std::string::npos)
      << warnings_.front();
}

}  // namespace
}  // namespace diff_drive_nav
