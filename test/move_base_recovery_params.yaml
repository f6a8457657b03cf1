# move_base_recovery.test: the controller never reports "blocked" (no detour), so the server's
# own limit decides: stopped 3 s in all -> clear and replan once; 3 s more -> abort.
controller:
  replan_timeout: 1000.0
move_base:
  max_blocked_time: 3.0
