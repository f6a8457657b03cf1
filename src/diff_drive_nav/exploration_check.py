"""How well a built map covers and agrees with the true world.

Used by the exploration rostest and bench/bench_exploration.py, so that the test's verdict and
the benchmark's figures come from the same measurement. Maps are nav_msgs/OccupancyGrid
messages (or anything with .info and .data); a cell of the built map is compared with the true
map's cell under its centre.
"""
import collections
import math

OCCUPIED = 65  # cells >= this are walls (the planner's and the localizer's threshold)


def is_solid(value, occupied=OCCUPIED):
    """A cell of the true world the robot cannot enter: a wall (>= occupied), or unknown (the
    simulator makes walls of a map's unknown cells: closedWorld)."""
    return not 0 <= value < occupied


def _cell_of(info, x, y):
    col = int(math.floor((x - info.origin.position.x) / info.resolution))
    row = int(math.floor((y - info.origin.position.y) / info.resolution))
    if 0 <= col < info.width and 0 <= row < info.height:
        return row * info.width + col
    return None


def reachable_free_cells(truth, start):
    """Indices of the true map's free cells 4-connected to the cell of start (x, y) [m]."""
    info = truth.info
    first = _cell_of(info, start[0], start[1])
    if first is None or not 0 <= truth.data[first] < OCCUPIED:
        return set()
    seen = {first}
    queue = collections.deque([first])
    while queue:
        index = queue.popleft()
        row, col = divmod(index, info.width)
        for r, c in ((row + 1, col), (row - 1, col), (row, col + 1), (row, col - 1)):
            if 0 <= r < info.height and 0 <= c < info.width:
                j = r * info.width + c
                if j not in seen and 0 <= truth.data[j] < OCCUPIED:
                    seen.add(j)
                    queue.append(j)
    return seen


def mapped_share(built, truth, start):
    """Share of the true free area reachable from start that the built map knows as free, and
    the number of reachable cells."""
    reachable = reachable_free_cells(truth, start)
    if not reachable:
        return 0.0, 0
    ti = truth.info
    known = 0
    for index in reachable:
        row, col = divmod(index, ti.width)
        x = ti.origin.position.x + (col + 0.5) * ti.resolution
        y = ti.origin.position.y + (row + 0.5) * ti.resolution
        j = _cell_of(built.info, x, y)
        known += j is not None and 0 <= built.data[j] < OCCUPIED
    return known / len(reachable), len(reachable)


def agreement(built, truth):
    """Share of built's known cells that agree with truth (a wall where the truth is solid, free
    where it is free), and their count; built cells off the true map are not counted."""
    bi, ti = built.info, truth.info
    known = agree = 0
    for row in range(bi.height):
        y = bi.origin.position.y + (row + 0.5) * bi.resolution
        for col in range(bi.width):
            value = built.data[row * bi.width + col]
            if value < 0:
                continue
            x = bi.origin.position.x + (col + 0.5) * bi.resolution
            j = _cell_of(ti, x, y)
            if j is None:
                continue
            known += 1
            agree += (value >= OCCUPIED) == is_solid(truth.data[j])
    return (agree / known if known else 0.0), known
