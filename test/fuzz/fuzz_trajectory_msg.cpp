// Fuzz harness: the Trajectory message check (fromMsg in ros/trajectory_conversions.h) on a
// diff_drive_nav/Trajectory deserialised from the input by ros::serialization, the bytes a
// subscriber's callback would get from the wire.
// roscpp's deserialiser resizes an array to its declared length before it checks that the
// stream holds that many elements: a 12-byte message can ask for 32 GB. That is roscpp's, not
// the package's, so inputs whose declared lengths exceed the bytes left are skipped here
// (ArraysFit) instead of ending every run in an out-of-memory report.
// Checks, besides the sanitizers: fromMsg returns a trajectory or throws std::invalid_argument;
// an accepted one has the message's knots and can be evaluated anywhere.
#include <ros/serialization.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

#include "diff_drive_nav/Trajectory.h"
#include "diff_drive_nav/ros/trajectory_conversions.h"

using namespace diff_drive_nav;

namespace
{
/// Walks the wire format of Trajectory.msg (Header: seq, stamp, frame_id; start_time; three
/// float64[]; final_heading): true when every declared length fits in the bytes left.
bool arraysFit(const std::uint8_t* data, std::size_t size)
{
  std::size_t at = 0;
  const auto length = [&](std::size_t element_size)
  {
    std::uint32_t count = 0;
    if (size - at < sizeof(count))
      return false;
    std::memcpy(&count, data + at, sizeof(count));
    at += sizeof(count);
    if (count > (size - at) / element_size)
      return false;
    at += count * element_size;
    return true;
  };
  const auto skip = [&](std::size_t bytes)
  {
    if (size - at < bytes)
      return false;
    at += bytes;
    return true;
  };
  return skip(4 + 8) && length(1) && skip(8) && length(8) && length(8) && length(8) && skip(8);
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  if (!arraysFit(data, size))
    return 0;
  Trajectory msg;
  try
  {
    ros::serialization::IStream stream(const_cast<std::uint8_t*>(data),
                                       static_cast<std::uint32_t>(size));
    ros::serialization::deserialize(stream, msg);
  }
  catch (const ros::serialization::StreamOverrunException&)
  {
    std::abort();  // arraysFit let through a message that does not fit
  }

  try
  {
    const SplineTrajectory trajectory = fromMsg(msg);
    if (trajectory.empty())
      return 0;
    if (trajectory.knotTimes() != msg.knot_times ||
        trajectory.segmentCount() + 1 != msg.knot_times.size())
      std::abort();
    const double duration = trajectory.duration();
    for (const double t : {-1.0, 0.0, 0.5 * duration, duration, duration + 1.0})
      trajectory.evaluate(t);
    for (std::size_t i = 0; i < trajectory.segmentCount(); ++i)
      trajectory.evaluateInSegment(i, 0.0);
  }
  catch (const std::invalid_argument&)
  {
  }
  return 0;
}
