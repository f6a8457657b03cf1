# move_base/progress: how far the running goal of the move_base server still is, for tools.
# Published at ~feedback_rate while a goal (move_base or move_base/follow_waypoints) runs, and
# once with status "succeeded" | "aborted" | "preempted" when it ends.
Header header                 # stamp: now; frame_id: the global frame
string status                 # planning | driving | braking | succeeded | aborted | preempted
string text                   # the status text of the goal when it ended
uint32 current_waypoint       # index of the waypoint driven to (0 for a move_base goal)
uint32 waypoints_reached      # waypoints passed so far
uint32 waypoint_count         # waypoints of the goal (1 for a move_base goal)
float64 distance_remaining    # to the last waypoint along the trajectory [m]
float64 time_remaining        # at the trajectory's timing [s]
time eta                      # stamp + time_remaining
