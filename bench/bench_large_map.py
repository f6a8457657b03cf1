#!/usr/bin/env python3
"""Maps at the limit: load and plan on a 10000 x 10000 map, and one over it.

    bench/bench_large_map.py --plan-map PLAN_MAP [--csv OUT_DIR] [--work DIR] [--size 10000]
                             [--only CASE] [--nodes]

Writes map_server maps (PGM + YAML, 0.05 m per cell) of SIZE x SIZE cells into DIR: free space
with a wall every 1000 cells (50 m), each with a door 2 m wide at alternating ends, so the way
from one corner to the other winds through every room. Then runs the planner on it through the
command-line tool plan_map (the library code the prm_planner node runs: map loading, inflation,
the PRM) under /usr/bin/time, once per case, and records the wall time (loading, inflation,
roadmap, query and drawing plan_map's PNG), the times plan_map prints (roadmap build, query)
and the peak resident memory. The last case is SIZE + 1 cells
wide, one column over the limit of 10^8 cells: it must be refused, and its refusal (the
message, and how fast and how little memory it took) is recorded too. Rows go to
OUT_DIR/large_map.csv. With --nodes, the same map also goes through the nodes: sim.launch
(map:=, simulated time) with a goal inside the first room through move_base; the row records
when the planner's inflated map came (the roadmap built), the goal's outcome and time, and each
node's peak resident memory (VmHWM). Measures; asserts nothing.
"""
import argparse
import csv
import os
import re
import subprocess
import time

import numpy

import sim_run
from bench_node_cpu import NODES

COLUMNS = ["case", "width", "height", "cells", "exit_status", "wall_seconds", "build_seconds",
           "query_seconds", "peak_rss_mb", "path_length", "message"]
NODES_COLUMNS = ["case", "ready_wall_seconds", "reached", "time_to_goal", "goal_wall_seconds",
                 "position_error", "peak_rss_mb_per_node", "message"]
NODES_START = (2.0, 2.0, 0.0)
NODES_GOAL = (30.0, 20.0, 0.0)  # inside the first room
NODES_READY_TIMEOUT = 1800.0  # [s] loading, publishing and inflating 10^8 cells, loaded machine
RESOLUTION = 0.05  # [m per cell]
ROOM = 1000  # cells between walls
WALL = 4  # cells
DOOR = 40  # cells


def write_map(folder, name, width, height):
    """The rooms map as name.pgm + name.yaml in folder; returns the YAML's path."""
    image = numpy.full((height, width), 254, dtype=numpy.uint8)  # free (white)
    image[:WALL, :] = image[-WALL:, :] = 0
    image[:, :WALL] = image[:, -WALL:] = 0
    for index, column in enumerate(range(ROOM, width - WALL, ROOM)):
        image[:, column:column + WALL] = 0
        # doors at the top and the bottom in turn (image rows: top first)
        rows = slice(WALL + 10, WALL + 10 + DOOR) if index % 2 else slice(
            height - WALL - 10 - DOOR, height - WALL - 10)
        image[rows, column:column + WALL] = 254
    pgm = os.path.join(folder, name + ".pgm")
    with open(pgm, "wb") as stream:
        stream.write(f"P5\n{width} {height}\n255\n".encode())
        stream.write(image.tobytes())
    yaml = os.path.join(folder, name + ".yaml")
    with open(yaml, "w") as stream:
        stream.write(f"image: {name}.pgm\nresolution: {RESOLUTION}\norigin: [0.0, 0.0, 0.0]\n"
                     "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n")
    return yaml


def run_case(plan_map, yaml, width, height, start, goal):
    command = ["/usr/bin/time", "-f", "peak_rss_kb %M", plan_map, yaml,
               *(f"{v:.2f}" for v in start[:2]), *(f"{v:.2f}" for v in goal[:2]),
               "--output", os.path.splitext(yaml)[0] + "_plan.png"]
    begin = time.monotonic()
    done = subprocess.run(command, capture_output=True, text=True, check=False)
    wall = time.monotonic() - begin
    output = done.stdout + done.stderr

    def number(pattern):
        match = re.search(pattern, output)
        return float(match.group(1)) if match else float("nan")

    lines = [line for line in output.splitlines()
             if line and not line.startswith(("peak_rss_kb", "  ("))]
    errors = [line for line in lines if line.startswith("plan_map:")]  # a refusal
    if errors:
        lines = errors
    return {
        "width": width, "height": height, "cells": width * height,
        "exit_status": done.returncode, "wall_seconds": f"{wall:.2f}",
        "build_seconds": number(r"roadmap[^\n]*?built in ([0-9.eE+-]+) s"),
        "query_seconds": number(r"query: ([0-9.eE+-]+) s"),
        "peak_rss_mb": f"{number(r'peak_rss_kb ([0-9]+)') / 1024.0:.0f}",
        "path_length": number(r"length ([0-9.eE+-]+)"),
        "message": " | ".join(lines[-3:]),
    }


def launch_pids():
    """pid of each node of NODES under this master, from the node's own XML-RPC API (a search of
    /proc by name would also find the nodes of other launches on the machine)."""
    import rosgraph
    import xmlrpc.client

    master = rosgraph.Master("/bench_large_map")
    pids = {}
    for node in NODES:
        try:
            _, _, pid = xmlrpc.client.ServerProxy(master.lookupNode("/" + node)).getPid(
                "/bench_large_map")
            pids[node] = pid
        except (rosgraph.MasterError, OSError):
            pass  # not running
    return pids


def nodes_mission(spec, out_dir):
    """In run_in_simulation's child process: waits for the system (the planner's inflated map),
    drives to the goal, records the row (large_map_nodes.csv) with every node's VmHWM."""
    import rospy
    from diff_drive_nav.mission import Mission

    begin = time.monotonic()
    rospy.init_node("bench_large_map", disable_signals=True)
    mission = Mission()
    row = {"case": "through_the_nodes", "reached": False}
    if not mission.wait_until_ready(timeout=spec["ready_timeout"]):
        row["message"] = f"the system was not ready within {spec['ready_timeout']:.0f} s"
    else:
        row["ready_wall_seconds"] = f"{time.monotonic() - begin:.1f}"
        goal_begin = time.monotonic()
        result = mission.go_to(*spec["goal"])
        row.update(reached=result.reached, time_to_goal=f"{result.time_to_goal:.1f}",
                   goal_wall_seconds=f"{time.monotonic() - goal_begin:.1f}",
                   position_error=f"{result.position_error:.4f}", message=result.summary())
    peaks = {}
    for node, pid in launch_pids().items():
        with open(f"/proc/{pid}/status") as status:
            for line in status:
                if line.startswith("VmHWM:"):
                    peaks[node] = int(line.split()[1]) // 1024
    row["peak_rss_mb_per_node"] = " ".join(f"{node}={mb}" for node, mb in sorted(peaks.items()))
    print(row, flush=True)
    sim_run.append_rows(os.path.join(out_dir, "large_map_nodes.csv"), NODES_COLUMNS,
                        [[row.get(column, "") for column in NODES_COLUMNS]])


def run_through_the_nodes(yaml, out_dir):
    """The map through sim.launch (simulated time, lockstep), a goal inside the first room."""
    path = os.path.join(out_dir, "large_map_nodes.csv")
    if os.path.exists(path):
        os.remove(path)
    spec = {"goal": NODES_GOAL, "ready_timeout": NODES_READY_TIMEOUT}
    sim_run.run_in_simulation("large_map nodes", __file__, spec, out_dir, "large_map_nodes.log",
                              sim_run.start_arguments(NODES_START, 1.0) + [f"map:={yaml}",
                                                                           "respawn:=false"],
                              NODES_READY_TIMEOUT + 600.0)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--plan-map", help="the plan_map executable (required)")
    parser.add_argument("--work", default=".", help="where the map files are written")
    parser.add_argument("--size", type=int, default=10000)
    parser.add_argument("--only", help="run this case alone; its row replaces the one in the CSV")
    parser.add_argument("--nodes", action="store_true",
                        help="also run the map through sim.launch (--only through_the_nodes: "
                        "that case alone)")
    args = sim_run.parse_arguments(parser, nodes_mission)
    if not args.plan_map:
        parser.error("--plan-map is required")
    os.makedirs(args.work, exist_ok=True)
    size = args.size
    side = size * RESOLUTION
    cases = [
        # name, width, height, start, goal: corner to corner through every room; then a short
        # query inside the first room; then one column over the limit
        ("corner_to_corner", size, size, (1.0, 1.0, 0.0), (side - 1.0, side - 1.0, 0.0)),
        ("within_a_room", size, size, (1.0, 1.0, 0.0), (20.0, 30.0, 0.0)),
        ("over_the_limit", size + 1, size, (1.0, 1.0, 0.0), (20.0, 30.0, 0.0)),
    ]
    rows = []
    written = {}
    path = os.path.join(args.csv, "large_map.csv")
    if args.only and os.path.exists(path):
        with open(path, newline="") as stream:
            rows = [r for r in csv.DictReader(stream) if r["case"] != args.only]
    for name, width, height, start, goal in cases:
        if args.only and name != args.only:
            continue
        if (width, height) not in written:
            written[(width, height)] = write_map(args.work, f"rooms_{width}x{height}", width, height)
        row = run_case(args.plan_map, written[(width, height)], width, height, start, goal)
        row["case"] = name
        print(row, flush=True)
        rows.append(row)
    order = [case[0] for case in cases]
    rows.sort(key=lambda r: order.index(r["case"]) if r["case"] in order else len(order))
    with open(path, "w", newline="") as stream:
        writer = csv.DictWriter(stream, fieldnames=COLUMNS)
        writer.writeheader()
        writer.writerows(rows)
    if args.nodes:
        yaml = written.get((size, size)) or write_map(args.work, f"rooms_{size}x{size}", size, size)
        run_through_the_nodes(yaml, args.csv)


if __name__ == "__main__":
    main()
