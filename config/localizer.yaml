# localizer: the scan-matching node (docs/localization.md). Localises on /map (localize) or
# builds /map from the scans (mapping); publishes map -> odom. Units: SI, angles in radians.
mode: localize            # localize: on the known /map; mapping: builds and publishes /map
x: 0.0                    # initial pose in the map frame [m] (sim.launch sets it from its args)
y: 0.0                    # [m]
theta: 0.0                # [rad]
# Frames and topics (navigation.launch sets them for a robot of its own).
map_frame: map
odom_frame: odom
base_frame: base_link
scan_topic: scan
map_topic: map            # localize: the map in; mapping: the built map out (latched)
transform_tolerance: 0.1  # map -> odom is stamped this long after its scan, as amcl does [s]
odom_timeout: 0.2         # a scan waits this long for odom -> base_link at its stamp [s]
# Match quality and the lost state.
min_quality: 0.5          # a match explaining fewer returns than this share is bad
lost_after: 5             # this many bad matches in a row: lost, map -> odom stops
max_coast_distance: 2.0   # a scan with too few returns to match coasts on the odometry up to
                          # this far from the last good match; beyond, it is a bad match [m]
inlier_distance: 0.1      # a return this near a wall is explained [m]
# Meant for a small correlative search around the odometry's prediction before Gauss-Newton
# on every scan; read and validated, but not used yet: tracking runs Gauss-Newton alone
# (docs/localization.md, "Every scan while tracking").
tracking_linear_window: 0.05  # half-width [m] (0 and 0: Gauss-Newton alone)
tracking_angular_window: 0.1  # half-width [rad]
field_max_distance: 0.5   # clamp of the distance field [m], > max_residual
max_residual: 0.2         # returns farther from a wall are outliers [m]
huber_delta: 0.03         # Huber weight threshold [m]
max_iterations: 20
convergence: 1.0e-5       # step size that ends the iterations [m, rad]
prior_linear_sigma: 0.1   # prior on the odometry's prediction, where the scan says nothing [m]
prior_angular_sigma: 0.1  # [rad]
residual_sigma: 0.01      # expected distance of a return to its wall [m]
max_points: 720           # returns used at most per scan
# Correlative search (the start, /initialpose, lost): a window around the guess.
search_linear_window: 0.5   # half-width [m]
search_angular_window: 0.35 # half-width [rad] (20 deg)
search_angular_step: 0.01   # [rad]
search_sigma: 0.05          # width of the smoothed score [m]
occupied_threshold: 65      # cells of /map >= this are walls
# Mapping: the log-odds grid built from the scans.
map_resolution: 0.05        # [m/cell]
map_initial_size: 10.0      # square around the start [m]; grows as the laser sees more
map_grow_margin: 2.0        # [m]
map_max_size: 200.0         # [m]
map_hit_log_odds: 0.9       # per return in a cell
map_miss_log_odds: -1.2     # per ray through a cell (a miss outweighs a hit: walls stay thin)
map_min_log_odds: -4.0
map_max_log_odds: 4.0
map_occupied_log_odds: 0.5  # published occupied above, free below its negative, else unknown
map_update_distance: 0.05   # a scan joins the map after this much motion [m]
map_update_angle: 0.05      # or this much turning [rad]
field_update_interval: 0.5  # the field matched against is rebuilt at most this often [s]
map_publish_period: 2.0     # /map at most this often [s]
map_file_base: map          # ~save_map with an empty name writes map.yaml / map.pgm
