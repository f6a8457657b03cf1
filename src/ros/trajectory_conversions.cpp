#include "diff_drive_nav/ros/trajectory_conversions.h"

#include <stdexcept>
#include <string>
#include <vector>

namespace diff_drive_nav
{
namespace
{
constexpr std::size_t kCoefficientsPerSegment = 4;

void appendCoefficients(const PiecewiseCubic& axis, std::vector<double>& coefficients)
{
  coefficients.reserve(kCoefficientsPerSegment * axis.segmentCount());
  for (const CubicSegment& segment : axis.segments())
    coefficients.insert(coefficients.end(), {segment.a, segment.b, segment.c, segment.d});
}

PiecewiseCubic axisFromMsg(const std::vector<double>& knot_times,
                           const std::vector<double>& coefficients, const char* field)
{
  const std::size_t segment_count = knot_times.size() - 1;
  if (coefficients.size() != kCoefficientsPerSegment * segment_count)
    throw std::invalid_argument(std::string(field) + " has " + std::to_string(coefficients.size()) +
                                " entries, " + std::to_string(knot_times.size()) +
                                " knot_times need " +
                                std::to_string(kCoefficientsPerSegment * segment_count));
  std::vector<CubicSegment> segments(segment_count);
  for (std::size_t i = 0; i < segment_count; ++i)
  {
    const double* c = &coefficients[kCoefficientsPerSegment * i];
    segments[i] = {c[0], c[1], c[2], c[3]};
  }
  return PiecewiseCubic(knot_times, std::move(segments));
}
}  // namespace

Trajectory toMsg(const SplineTrajectory& trajectory, const std::string& frame_id,
                 const ros::Time& start_time)
{
  Trajectory msg;
  msg.header.frame_id = frame_id;
  msg.header.stamp = start_time;
  msg.start_time = start_time;
  msg.final_heading = trajectory.finalHeading();
  if (trajectory.empty())
    return msg;
  msg.knot_times = trajectory.knotTimes();
  appendCoefficients(trajectory.x(), msg.x_coefficients);
  appendCoefficients(trajectory.y(), msg.y_coefficients);
  return msg;
}

SplineTrajectory fromMsg(const Trajectory& msg)
{
  try
  {
    const bool no_segments = msg.x_coefficients.empty() && msg.y_coefficients.empty();
    if (msg.knot_times.size() <= 1 && no_segments)
      return SplineTrajectory(PiecewiseCubic(), PiecewiseCubic(), msg.final_heading);
    if (msg.knot_times.size() < 2)
      throw std::invalid_argument("coefficients need at least two knot_times");
    return SplineTrajectory(axisFromMsg(msg.knot_times, msg.x_coefficients, "x_coefficients"),
                            axisFromMsg(msg.knot_times, msg.y_coefficients, "y_coefficients"),
                            msg.final_heading);
  }
  catch (const std::invalid_argument& error)
  {
    throw std::invalid_argument(std::string("Trajectory message: ") + error.what());
  }
}

}  // namespace diff_drive_nav
