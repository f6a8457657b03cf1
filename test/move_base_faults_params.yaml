# move_base_faults.test: the test publishes map -> odom itself (and stops, to lose the pose).
simulator:
  publish_map_to_odom: false
