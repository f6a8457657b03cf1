#include <gtest/gtest.h>

#include "expect_rejected.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "diff_drive_nav/core/trajectory_generator_params.h"

namespace diff_drive_nav
{
namespace
{
TEST(TrajectoryGeneratorParams, DefaultsAreValid)
{
  EXPECT_NO_THROW(TrajectoryGeneratorParams().validate());
}

TEST(TrajectoryGeneratorParams, RejectsEachBadParameterByName)
{
  TrajectoryGeneratorParams params;
  params.limits.max_acceleration = 0.0;
  expectRejected(params, "max_acceleration");
  params = TrajectoryGeneratorParams();
  params.limits.max_linear_speed = std::nan("");
  expectRejected(params, "max_linear_speed");
  params = TrajectoryGeneratorParams();
  params.corner_check.max_corner_rounds = -2;
  expectRejected(params, "max_corner_rounds");
  params = TrajectoryGeneratorParams();
  params.corner_check.min_split_length = 0.0;
  expectRejected(params, "min_split_length");
  params = TrajectoryGeneratorParams();
  params.corner_clearance_margin = -0.01;
  expectRejected(params, "corner_clearance_margin");
  params = TrajectoryGeneratorParams();
  params.corner_check.clearance = -0.01;
  expectRejected(params, "corner_clearance");
  params = TrajectoryGeneratorParams();
  params.path_sample_period = -0.05;
  expectRejected(params, "path_sample_period");
  params = TrajectoryGeneratorParams();
  params.knot_spacing = 0.0;
  expectRejected(params, "knot_spacing");
  params = TrajectoryGeneratorParams();
  params.corner_length = -0.1;
  expectRejected(params, "corner_length");
  params = TrajectoryGeneratorParams();
  params.handover_lead = 0.0;
  expectRejected(params, "handover_lead");
  params = TrajectoryGeneratorParams();
  params.transform_timeout = -1.0;
  expectRejected(params, "transform_timeout");
  params = TrajectoryGeneratorParams();
  params.max_plan_age = 0.0;
  expectRejected(params, "max_plan_age");
  params = TrajectoryGeneratorParams();
  params.map_frame.clear();
  expectRejected(params, "map_frame");
  params = TrajectoryGeneratorParams();
  params.robot_frame.clear();
  expectRejected(params, "robot_frame");
  params = TrajectoryGeneratorParams();
  params.robot_frame = params.map_frame;
  expectRejected(params, "robot_frame");
  params = TrajectoryGeneratorParams();
  params.inflated_map_topic.clear();
  expectRejected(params, "inflated_map_topic");
}

}  // namespace
}  // namespace diff_drive_nav
