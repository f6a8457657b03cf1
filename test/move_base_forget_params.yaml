# move_base_forget.test: the controller marks an obstacle after 2 s stopped instead of 5 s.
controller:
  replan_timeout: 2.0
