#include "diff_drive_nav/core/trajectory_generator_params.h"

#include "diff_drive_nav/core/validation.h"

namespace diff_drive_nav
{
void TrajectoryGeneratorParams::validate() const
{
  limits.validate();
  corner_check.validate();
  requireNonNegative("corner_clearance_margin", corner_clearance_margin);
  requirePositive("path_sample_period", path_sample_period);
  requirePositive("knot_spacing", knot_spacing);
  requireNonNegative("corner_length", corner_length);
  requirePositive("handover_lead", handover_lead);
  requireNonNegative("transform_timeout", transform_timeout);
  requirePositive("max_plan_age", max_plan_age);
  requireNonEmpty("map_frame", map_frame, "a frame");
  requireNonEmpty("robot_frame", robot_frame, "a frame");
  requireDifferent("robot_frame", robot_frame, "map_frame", map_frame);
  requireNonEmpty("inflated_map_topic", inflated_map_topic, "a topic");
}

}  // namespace diff_drive_nav
