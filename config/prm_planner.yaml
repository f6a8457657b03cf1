# prm_planner: the probabilistic roadmap (SPEC §2). robot_radius (the inflation) comes from
# config/robot.yaml; a private ~robot_radius overrides it. Defaults equal PrmParams,
# InflationParams and PrmPlannerNodeParams.
num_samples: 500          # N: roadmap nodes of the first build for each map
max_samples: 16000        # the roadmap doubles (N, 2N, 4N, ...) up to this when a query fails
max_neighbors: 15         # k nearest nodes each node tries to connect to (0: no limit)
connection_radius: 0.0    # longest roadmap edge [m] (0: no limit)
seed: 1                   # sampler seed: same map, seed and queries -> same plans
simplify_path: true       # shortcut the roadmap path (every shortcut collision-checked)
max_simplify_rounds: 8    # corner-cutting rounds of the shortcut
safety_margin: 0.03       # clearance kept on top of robot_radius (tracking error) [m]
cover_cells: false        # grow by a cell diagonal more (the old whole-cell rule); the clearance
                          # is exact without it: robot_radius + safety_margin to the cell squares
allow_unknown: false      # unknown cells (-1) are free space when true, obstacles when false
occupied_threshold: 65    # map cells >= this (0..100) are obstacles
global_frame: map         # frame of the map and the plan
robot_frame: base_link    # the robot, for the start of a /move_base_simple/goal
transform_timeout: 0.5    # wait for tf [s]
