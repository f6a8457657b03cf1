# obstacle_detour.test: detour after 2 s instead of the default 5 s.
controller:
  replan_timeout: 2.0
