#!/usr/bin/env python3
"""Draws the package's default map, maps/default.pgm + maps/default.yaml (map_server format).

A 10 m x 8 m floor at 0.05 m/pixel: four rooms joined by 1.0 m doors, a few obstacles, and free
space around the robot's default start pose (x = 1.0, y = 1.0, theta = 0) in the lower-left room.
Run it again after changing the layout and commit both outputs:
    scripts/lib/draw_default_map.py maps
"""
import math
import os
import sys

RESOLUTION = 0.05  # [m/pixel]
WIDTH_M, HEIGHT_M = 10.0, 8.0
FREE, OCCUPIED = 254, 0  # the pixel values map_server's map_saver writes
WALL = 0.10  # wall thickness [m]

# Walls and box obstacles as rectangles (x_min, y_min, x_max, y_max) in the map frame [m].
RECTANGLES = [
    # Outer walls.
    (0.0, 0.0, WIDTH_M, WALL),
    (0.0, HEIGHT_M - WALL, WIDTH_M, HEIGHT_M),
    (0.0, 0.0, WALL, HEIGHT_M),
    (WIDTH_M - WALL, 0.0, WIDTH_M, HEIGHT_M),
    # West rooms A (south, start) and B (north), door x in [2.5, 3.5].
    (0.0, 4.5, 2.5, 4.5 + WALL),
    (3.5, 4.5, 4.0, 4.5 + WALL),
    # Wall between west and east, doors A-C y in [2.0, 3.0] and B-D y in [6.0, 7.0].
    (4.0, 0.0, 4.0 + WALL, 2.0),
    (4.0, 3.0, 4.0 + WALL, 6.0),
    (4.0, 7.0, 4.0 + WALL, HEIGHT_M),
    # East rooms C (south) and D (north), door x in [8.0, 9.0].
    (4.0, 4.0, 8.0, 4.0 + WALL),
    (9.0, 4.0, WIDTH_M, 4.0 + WALL),
    # Obstacles: a table in A, a cabinet in B, a crate in C.
    (2.0, 2.6, 2.6, 3.2),
    (1.0, 6.2, 1.8, 6.8),
    (6.0, 1.0, 6.8, 1.6),
]
# Round pillars (x, y, radius) [m].
CIRCLES = [(7.0, 6.0, 0.3), (6.0, 3.0, 0.2)]


def occupied(x, y):
    """True when the point (x, y) [m] lies in a wall or an obstacle."""
    if any(x0 <= x <= x1 and y0 <= y <= y1 for x0, y0, x1, y1 in RECTANGLES):
        return True
    return any(math.hypot(x - cx, y - cy) <= r for cx, cy, r in CIRCLES)


def draw(folder):
    width = round(WIDTH_M / RESOLUTION)
    height = round(HEIGHT_M / RESOLUTION)
    pixels = bytearray()
    for row in range(height):  # image row 0 is the top of the map
        y = HEIGHT_M - (row + 0.5) * RESOLUTION
        for col in range(width):
            x = (col + 0.5) * RESOLUTION
            pixels.append(OCCUPIED if occupied(x, y) else FREE)
    with open(os.path.join(folder, "default.pgm"), "wb") as image:
        image.write(b"P5\n# diff_drive_nav default map\n%d %d\n255\n" % (width, height))
        image.write(pixels)
    with open(os.path.join(folder, "default.yaml"), "w") as yaml:
        yaml.write(
            "# The package's default map, drawn by scripts/lib/draw_default_map.py.\n"
            "# Four rooms joined by 1.0 m doors; the robot starts at (1.0, 1.0) in the south-west room.\n"
            "image: default.pgm\n"
            "resolution: %.2f\n"
            "origin: [0.0, 0.0, 0.0]\n"
            "negate: 0\n"
            "occupied_thresh: 0.65\n"
            "free_thresh: 0.196\n"
            "mode: trinary\n" % RESOLUTION)


if __name__ == "__main__":
    draw(sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "..", "maps"))
