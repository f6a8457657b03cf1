# explorer: frontier exploration through the move_base action (sim.launch
# explore:=true with localization:=mapping). Defaults equal ExplorerParams (core/exploration.h).
occupied_threshold: 65     # /map cells >= this are walls; known free cells are in [0, this)
min_frontier_size: 8       # frontiers of fewer cells are ignored [cells]
blacklist_radius: 0.5      # a blacklisted target excludes frontier cells this near it [m]
global_frame: map
robot_frame: base_link
target_clearance: 0.3      # a target keeps this far from walls (> robot_radius + safety_margin) [m]
escape_radius: 0.5         # a robot near a wall searches from the free cells this near it [m]
target_reach: 0.3          # a target is open while a frontier cell lies this near it [m]
goal_timeout: 120.0        # a frontier goal not reached within this is cancelled, blacklisted [s]
update_period: 1.0         # frontiers are looked for at most this often [s]
return_to_start: true      # when no frontier is left, drive back to the start
save_map: true             # then save the map through save_map_service
save_map_service: localizer/save_map
inflated_map_topic: prm_planner/inflated_map  # no goal before the planner has a map (its inflated map)
map_file: ""               # the name given to save_map ('' = the localizer's map_file_base)
