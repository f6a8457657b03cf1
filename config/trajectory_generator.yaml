# trajectory_generator: turns /plan into the timed C2 cubic spline /trajectory (SPEC §3).
# The speed limits max_linear_speed [m/s] and max_angular_speed [rad/s] come from
# config/robot.yaml (a private ~max_linear_speed overrides the shared one).
max_acceleration: 0.5        # peak |acceleration| of the reference [m/s^2]
max_corner_rounds: 10        # corner check: refit rounds at most
min_split_length: 0.02       # corner check: an edge shorter than this is not split again [m]
corner_clearance_margin: 0.02  # corner check: the trajectory keeps robot_radius + this from the
                             # walls wherever the plan's edges do, exactly (not by cells) [m]
path_sample_period: 0.05     # time between the poses of ~path [s]
knot_spacing: 0.25           # knots at most this far apart along a plan's long edges, so the
                             # spline can accelerate, cruise at max_linear_speed and brake [m]
corner_length: 1.0           # no extra knot this near a corner: room for the spline to turn [m]
handover_lead: 0.1           # a plan while moving starts from the reference's state this long
                             # after it arrives (position, velocity: no braking) [s]
transform_timeout: 0.2       # wait for the transform of a plan not in map_frame [s]
max_plan_age: 1.0            # a plan stamped further from now (or unstamped) is refused: a latched /plan never replays [s]
map_frame: map               # frame of /trajectory and of the corner check
robot_frame: base_link       # the robot's frame: a plan from rest must start where it stands
inflated_map_topic: /prm_planner/inflated_map   # the planner's inflated map (robot as a point)
