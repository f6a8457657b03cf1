#!/usr/bin/env python3
"""Soak benchmark: many random goals over the three map_server maps.

    bench/bench_soak.py --benchmark-dir DIR [--csv OUT_DIR] [--goals 200]
        [--real-time-factor 5] [--seed 1] [--maps NAME ...]

The goals are split evenly over the maps (turtlebot3_world, willow, nav2_depot). For each map it
starts launch/sim.launch (use_sim_time, the given real_time_factor) with a ROS master of its
own on a free port, and a mission in a child process that draws its goals at random (fixed
seed) among the cells that are free in the planner's inflated map and connected to the robot's
start there, between MIN_HOP and MAX_HOP metres (straight line) from the previous goal, with a
random heading, and sends them one after the other through diff_drive_nav.mission (move_base
action). Per goal (soak_goals.csv): reached, plan length, time to goal (simulated), final
errors, collisions so far, the wall time and the simulated time elapsed (their ratio is the
real-time factor the machine held). Per node (soak_memory.csv): resident memory (VmRSS) after
the warm-up goals and after the last goal, and its peak in between (sampled after each goal),
from /proc of the pid the node reports itself (getPid over its XML-RPC API, so the nodes of
other masters on the machine are never counted); the growth after warm-up is also given for the
anonymous part (RssAnon: heap, stacks; VmRSS adds the file-backed pages of the binary and its
libraries, which come and go with the page cache). Per node over time (soak_memory_samples.csv):
VmRSS and RssAnon every SAMPLE_PERIOD of wall time, with the simulated time and the goal under
way. Measures; asserts nothing. Needs the workspace's setup.bash sourced.
"""
import argparse
import math
import os
import random
import sys
import threading
import time
import xmlrpc.client

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sim_run import (CsvFile, append_rows, parse_arguments, run_in_simulation,  # noqa: E402
                     start_arguments)

# name, map_server YAML under mapserver/, start [x, y, yaw] (those of bench_end_to_end.py)
MAPS = [
    ("turtlebot3_world", "turtlebot3_world/map.yaml", [-2.0, -0.5, 0.0]),
    ("willow", "willow/willow-2010-02-18-0.10.yaml", [28.0, 10.0, 0.0]),
    ("nav2_depot", "nav2_depot/depot.yaml", [20.0, 8.5, 0.0]),
]
NODES = ["simulator", "motor_driver", "map_publisher", "prm_planner", "move_base",
         "trajectory_generator", "controller", "robot_state_publisher"]
GOAL_COLUMNS = ["map", "goal", "x", "y", "yaw", "planned", "reached", "plan_length",
                "time_to_goal", "position_error", "heading_error", "collisions", "wall_seconds",
                "sim_seconds", "real_time_factor", "reason"]
MEMORY_COLUMNS = ["map", "node", "goals", "warm_up_goals", "rss_warm_kb", "rss_end_kb",
                  "rss_peak_kb", "growth_kb", "anon_warm_kb", "anon_end_kb", "anon_growth_kb"]
SAMPLE_COLUMNS = ["map", "wall_seconds", "sim_seconds", "goal", "node", "rss_kb", "anon_kb"]
SAMPLE_PERIOD = 5.0  # [s] of wall time between two samples of soak_memory_samples.csv
WARM_UP_GOALS = 5  # memory is measured from after these goals on
MIN_HOP = 1.5  # [m] from the previous goal
MAX_HOP = 10.0  # [m]
# Wall-clock limit for one map's mission, on top of what Mission.go_to bounds itself [s].
MISSION_TIMEOUT = 7200.0


def run_map(name, map_file, start, goals, seed, out_dir, real_time_factor):
    spec = {"map": name, "goals": goals, "seed": seed, "start": start,
            "real_time_factor": real_time_factor}
    run_in_simulation(name, __file__, spec, out_dir, f"soak_{name}.log",
                      [f"map:={map_file}"] + start_arguments(start, real_time_factor),
                      MISSION_TIMEOUT, extra_env={"ROS_IP": "127.0.0.1"})


def node_pids(caller):
    """pid of each node of NODES registered with this master (its own getPid answer)."""
    import rosgraph
    import rosnode

    master = rosgraph.Master(caller)
    pids = {}
    for node in NODES:
        try:
            uri = rosnode.get_api_uri(master, "/" + node, skip_cache=True)
            code, _, pid = xmlrpc.client.ServerProxy(uri).getPid(caller)
            if code == 1:
                pids[node] = pid
        except (rosnode.ROSNodeIOException, OSError, xmlrpc.client.Error, TypeError):
            pass
    return pids


def memory_kb(pid):
    """(VmRSS, RssAnon) of a process [kB], None when it is gone."""
    values = {}
    try:
        with open(f"/proc/{pid}/status") as status:
            for line in status:
                key = line.split(":", 1)[0]
                if key in ("VmRSS", "RssAnon"):
                    values[key] = int(line.split()[1])
    except OSError:
        return None
    if len(values) < 2:
        return None
    return values["VmRSS"], values["RssAnon"]


class MemorySampler(threading.Thread):
    """Every SAMPLE_PERIOD of wall time, each node's memory_kb into soak_memory_samples.csv."""

    def __init__(self, map_name, pids, out_dir):
        super().__init__(daemon=True)
        self._map, self._pids, self._out_dir = map_name, pids, out_dir
        self._begin = time.monotonic()
        self._done = threading.Event()
        self.goal = 0  # the goal under way (set by the mission)

    def run(self):
        import rospy

        path = os.path.join(self._out_dir, "soak_memory_samples.csv")
        with CsvFile(path, SAMPLE_COLUMNS) as out:
            while not self._done.is_set():
                wall, sim = time.monotonic() - self._begin, rospy.get_rostime().to_sec()
                for node, pid in self._pids.items():
                    memory = memory_kb(pid)
                    if memory is not None:
                        out.write([self._map, f"{wall:.1f}", f"{sim:.1f}", self.goal, node,
                                   memory[0], memory[1]])
                self._done.wait(SAMPLE_PERIOD)

    def stop(self):
        self._done.set()
        self.join()


def reachable_cells(grid, start):
    """World (x, y) of the free cells of an OccupancyGrid 4-connected to start's cell."""
    info = grid.info
    width, height, resolution = info.width, info.height, info.resolution
    ox, oy = info.origin.position.x, info.origin.position.y
    column = int(math.floor((start[0] - ox) / resolution))
    row = int(math.floor((start[1] - oy) / resolution))
    data = grid.data
    if not (0 <= column < width and 0 <= row < height) or data[row * width + column] != 0:
        return []
    seen = bytearray(width * height)
    seen[row * width + column] = 1
    frontier = [row * width + column]
    cells = []
    while frontier:
        index = frontier.pop()
        r, c = divmod(index, width)
        cells.append((ox + (c + 0.5) * resolution, oy + (r + 0.5) * resolution))
        for dr, dc in ((1, 0), (-1, 0), (0, 1), (0, -1)):
            nr, nc = r + dr, c + dc
            if 0 <= nr < height and 0 <= nc < width:
                neighbour = nr * width + nc
                if not seen[neighbour] and data[neighbour] == 0:
                    seen[neighbour] = 1
                    frontier.append(neighbour)
    return cells


def draw_goals(cells, start, count, rng):
    """count goals [x, y, yaw]: each MIN_HOP..MAX_HOP from the previous one (start first)."""
    goals = []
    x, y = start[0], start[1]
    for _ in range(count):
        near = [p for p in cells if MIN_HOP <= math.hypot(p[0] - x, p[1] - y) <= MAX_HOP]
        gx, gy = rng.choice(near if near else cells)
        goals.append([gx, gy, rng.uniform(-math.pi, math.pi)])
        x, y = gx, gy
    return goals


def mission(spec, out_dir):
    """In the child process: one map's random goals, memory sampled after each."""
    import rospy
    from nav_msgs.msg import OccupancyGrid

    from diff_drive_nav.rostest_fixture import controller_mission

    rospy.init_node("bench_soak")
    caller = rospy.get_name()
    runner = controller_mission()
    if not runner.wait_until_ready(120.0):
        print(f"{spec['map']}: the system did not come up", flush=True)
        return
    grid = rospy.wait_for_message("/prm_planner/inflated_map", OccupancyGrid, 60.0)
    cells = reachable_cells(grid, spec["start"])
    if not cells:
        print(f"{spec['map']}: the start is not free in the inflated map", flush=True)
        return
    goals = draw_goals(cells, spec["start"], spec["goals"], random.Random(spec["seed"]))
    pids = node_pids(caller)
    warm, peak, end = {}, {}, {}
    done = 0
    sampler = MemorySampler(spec["map"], pids, out_dir)
    sampler.start()
    with CsvFile(os.path.join(out_dir, "soak_goals.csv"), GOAL_COLUMNS) as out:
        for index, goal in enumerate(goals):
            sampler.goal = index
            wall, sim = time.monotonic(), rospy.get_rostime().to_sec()
            result = runner.go_to(*goal)
            wall, sim = time.monotonic() - wall, rospy.get_rostime().to_sec() - sim
            print(f"{spec['map']} {index}: {result.summary()}", flush=True)
            out.write([spec["map"], index] + [f"{v:.3f}" for v in goal] + [
                result.planned, result.reached, result.plan_length, result.time_to_goal,
                result.position_error, result.heading_error, runner.collisions, f"{wall:.2f}",
                f"{sim:.2f}", f"{sim / wall:.3f}" if wall > 0 else "", result.reason])
            done = index + 1
            for node, pid in pids.items():
                memory = memory_kb(pid)
                if memory is None:
                    continue
                if index + 1 == WARM_UP_GOALS:
                    warm[node] = memory
                if index + 1 >= WARM_UP_GOALS:
                    peak[node] = max(peak.get(node, 0), memory[0])
                end[node] = memory
            if rospy.is_shutdown():
                break
    sampler.stop()
    append_rows(os.path.join(out_dir, "soak_memory.csv"), MEMORY_COLUMNS,
                [[spec["map"], node, done, WARM_UP_GOALS, warm[node][0], end[node][0],
                  peak[node], end[node][0] - warm[node][0], warm[node][1], end[node][1],
                  end[node][1] - warm[node][1]] for node in NODES if node in warm])


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--goals", type=int, default=200, help="in all, split over the maps")
    parser.add_argument("--real-time-factor", type=float, default=5.0)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--maps", nargs="+", help="run only these maps (by name)")
    args = parse_arguments(parser, mission, benchmark_dir=True)
    maps = [m for m in MAPS if not args.maps or m[0] in args.maps]
    for index, (name, map_path, start) in enumerate(maps):
        # 200 over 3 maps: 67, 67, 66
        count = args.goals // len(maps) + (1 if index < args.goals % len(maps) else 0)
        begin = time.monotonic()
        map_file = os.path.join(os.path.abspath(args.benchmark_dir), "mapserver", map_path)
        # The seed by the map's place in MAPS: a run of some maps (--maps) draws their goals
        # as the run of all does.
        seed = args.seed + [m[0] for m in MAPS].index(name)
        run_map(name, map_file, start, count, seed, args.csv, args.real_time_factor)
        print(f"{name}: {count} goals at real_time_factor {args.real_time_factor:g}: "
              f"{time.monotonic() - begin:.0f} s wall", flush=True)


if __name__ == "__main__":
    main()
