# move_base: the move_base-compatible navigation server. Defaults equal
# NavigationServerParams. Planner: prm_planner/plan_path; controller: controller/state, ~brake,
# ~clear_obstacles, ~obstacle_state.
global_frame: map          # frame of the plan and the controller
robot_frame: base_link     # the robot
feedback_rate: 10.0        # action feedback and move_base/progress [Hz], >= 5
transform_timeout: 0.5     # a goal's frame must transform to global_frame within this [s]
plan_timeout: 60.0         # the planner's answer for one goal (all its legs) [s]
controller_timeout: 5.0    # the controller must take the trajectory and keep reporting [s]
pose_timeout: 3.0          # the controller without a pose this long: abort "pose lost" [s]
max_blocked_time: 20.0     # stopped for obstacles this long in all: clear and replan once; the
                           # next time: abort [s]
brake_timeout: 5.0         # a cancel waits this long for the controller to report rest [s]
waypoint_tolerance: 0.25   # follow_waypoints: an intermediate waypoint is passed within [m]
replan_on_map_update: true # a new map (the growing map of mapping mode) that blocks the rest of
                           # the trajectory replans the goal
