// Fuzz harness: the serial motor backend's receive path (SerialMotorBackend::receive, the state
// machine of its reader thread) on garbage, without a port (SerialMotorBackend::withoutPort).
// Input: two bytes of ticks_per_revolution (little endian; 0 must be refused), then chunks,
// each one length byte (1 + byte % 64 bytes follow) and that many received bytes. The driver's
// clock advances 10 ms per chunk.
// Checks, besides the sanitizers: every sample is finite and stamped with the clock, the
// frame counters never go back, status() and the log messages are never empty.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include "diff_drive_nav/io/serial_motor_backend.h"

using namespace diff_drive_nav;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  if (size < 2)
    return 0;
  SerialBackendParams params;
  params.port = "fuzz";
  params.ticks_per_revolution = data[0] | (data[1] << 8);
  double now = 0.0;
  std::unique_ptr<SerialMotorBackend> backend;
  try
  {
    backend = SerialMotorBackend::withoutPort(
        params, [&now] { return now; },
        [](LogLevel, const std::string& text)
        {
          if (text.empty())
            std::abort();
        });
  }
  catch (const std::invalid_argument&)
  {
    if (params.ticks_per_revolution > 0)
      std::abort();
    return 0;
  }
  if (params.ticks_per_revolution <= 0)
    std::abort();

  std::vector<EncoderSample> samples;
  std::uint64_t good = 0, bad = 0;
  std::size_t offset = 2;
  while (offset < size)
  {
    const std::size_t length = std::min<std::size_t>(1 + data[offset] % 64, size - offset - 1);
    ++offset;
    now += 0.01;
    backend->receive(reinterpret_cast<const char*>(data + offset), length);
    offset += length;
    if (backend->goodFrames() < good || backend->badFrames() < bad)
      std::abort();
    good = backend->goodFrames();
    bad = backend->badFrames();
    samples.clear();
    backend->takeSamples(samples);
    for (const EncoderSample& sample : samples)
      if (sample.stamp != now || !std::isfinite(sample.position.right) ||
          !std::isfinite(sample.position.left) || !std::isfinite(sample.velocity.right) ||
          !std::isfinite(sample.velocity.left))
        std::abort();
  }
  backend->command(WheelVoltages{1.0, -1.0});
  if (backend->status().empty())
    std::abort();
  return 0;
}
