# The package's default map, drawn by scripts/lib/draw_default_map.py.
# Four rooms joined by 1.0 m doors; the robot starts at (1.0, 1.0) in the south-west room.
image: default.pgm
resolution: 0.05
origin: [0.0, 0.0, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
mode: trinary
