# map_publisher: serves a map_server-format map as the latched /map, /map_metadata and the
# /static_map service. ~map_file (a map_server YAML, or a Moving AI .map) has no default: the
# launch file sets it, e.g. to $(find diff_drive_nav)/maps/default.yaml.
frame_id: map   # frame of the published grid
