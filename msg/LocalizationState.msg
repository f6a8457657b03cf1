# The localisation node's state after each scan (~state).
Header header
string state           # waiting_for_map | initializing | tracking | lost
bool good              # this scan matched (quality >= min_quality)
float64 quality        # share of the returns within inlier_distance of a wall, 0..1
float64 rms_residual   # RMS distance of the inlying returns to their walls [m]
int32 points           # returns used
int32 invalid_ranges   # readings dropped (NaN, -inf, out of the limits)
bool searched          # a correlative search was run (start, /initialpose, lost)
bool coasting          # too few returns to match: the pose is the odometry's prediction (not a bad match)
float64 match_time     # wall time of the match [s]
string problem         # why the scan did not match, when it did not
