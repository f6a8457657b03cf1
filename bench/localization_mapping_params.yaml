# bench_localization.py, mapping scenarios: the planner (and the trajectory generator's corner
# check, which uses the planner's inflated map) treat never-seen cells as free, so that the
# frontier of the growing map does not read as a wall next to the robot.
prm_planner: {allow_unknown: true}
