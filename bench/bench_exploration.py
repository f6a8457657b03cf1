#!/usr/bin/env python3
"""Unknown terrain and exploration benchmark.

    bench/bench_exploration.py --benchmark-dir DIR [--csv OUT_DIR] [--quick] [--maps NAME...]
                               [--real-time-factor F] [--no-goals] [--no-explore]
                               [--explore-maps NAME...] [--exploration-timeout S]

Each run starts launch/sim.launch (use_sim_time, real_time_factor F, default 2) with a ROS master of its
own on a free port (bench/sim_run.py):
- goals: on the package's default map and the three map_server maps of the benchmark folder,
  the end-to-end benchmark's goals (bench_end_to_end.SCENARIOS, without its preemptions), once
  on the known map (`localization:=truth`: the baseline) and once through unknown terrain
  (`localization:=mapping`: no map given to the navigation, the localizer builds it while the
  robot drives). Per goal: reached, collisions, time to goal; the ratio of the unknown-terrain
  time to the known-map time of the same goal -> OUT_DIR/exploration_goals.csv.
- explore: `explore:=true` on the default map and turtlebot3_world (--explore-maps: others;
  an exploration not done within --exploration-timeout S is measured as it stands): time until the explorer
  reports done, path driven (the true trail), share of the true free area reachable from the
  start that the built map knows as free, agreement of the saved map with the true map, back at
  the start or not -> OUT_DIR/exploration.csv.
- In every run, each roadmap build or update of prm_planner (its log line "roadmap of N nodes
  built in T s" or "... updated in T s" on /rosout_agg): on a growing map one per map update, against the period of the map
  updates and against the known map's builds -> OUT_DIR/exploration_rebuilds.csv.
Measures; asserts nothing. --quick: the default map only. Needs the workspace's setup.bash
sourced (scripts/bench does it).
"""
import argparse
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_end_to_end import SCENARIOS, scenario_map_file  # noqa: E402
from sim_run import (append_rows, parse_arguments, percentile, run_in_simulation,  # noqa: E402
                     start_arguments, wait_for_maps)

GOAL_COLUMNS = ["map", "mode", "goal", "x", "y", "yaw", "planned", "reached", "plan_length",
                "time_to_goal", "collisions", "reason"]
EXPLORE_COLUMNS = ["map", "finished", "state", "time", "path_length", "mapped_share",
                   "reachable_cells", "agreement", "known_cells", "saved_agreement",
                   "returned", "return_distance", "collisions"]
REBUILD_COLUMNS = ["map", "run", "rebuilds", "median", "p95", "max", "period", "cpu_median",
                   "cpu_p95", "cpu_max"]
EXPLORE_MAPS = ["default", "turtlebot3_world"]
EXPLORATION_TIMEOUT = 1200.0  # [s of simulated time]
MISSION_TIMEOUT = 1500.0  # [s wall], at least; an exploration gets twice its own time as well
MAP_UPDATE_PERIOD = 2.0  # the localizer's map_publish_period (config/localizer.yaml) [s]
# A full build ("built in") or, on a map that changed a part of the last one, the roadmap's
# update ("updated in", PrmPlanner::updateMap); either: "(T s of CPU)" or "(T s of CPU; ...)".
BUILD_LINE = re.compile(r"prm_planner: new map .*roadmap of (\d+) nodes (?:built|updated) in "
                        r"([0-9.]+) s(?: \(([0-9.]+) s of CPU[;)])?")


def run(name, map_file, start, arguments, spec, out_dir, real_time_factor):
    # A loaded machine runs the simulated clock slower than asked: twice the simulated time.
    wall_timeout = max(MISSION_TIMEOUT, 2.0 * spec.get("timeout", 0.0) / real_time_factor)
    run_in_simulation(name, __file__, spec, out_dir, f"exploration_{name}.log",
                      [f"map:={map_file}"] + start_arguments(start, real_time_factor) + arguments,
                      wall_timeout)


def append(out_dir, name, columns, rows):
    append_rows(os.path.join(out_dir, name + ".csv"), columns, rows)


class Watch:
    """The planner's rebuild times (from /rosout_agg) and the true path length driven."""

    def __init__(self):
        import rospy
        from nav_msgs.msg import Odometry
        from rosgraph_msgs.msg import Log

        self.builds = []  # [s] wall clock, as the node measures
        self.cpu = []  # [s] the building thread's CPU time (what the load does not stretch)
        self.path_length = 0.0
        self._last = None
        rospy.Subscriber("/rosout_agg", Log, self._on_log)
        rospy.Subscriber("/simulator/ground_truth", Odometry, self._on_truth)

    def _on_log(self, msg):
        if msg.name == "/prm_planner":
            match = BUILD_LINE.search(msg.msg)
            if match:
                self.builds.append(float(match.group(2)))
                if match.group(3):
                    self.cpu.append(float(match.group(3)))

    def _on_truth(self, msg):
        p = msg.pose.pose.position
        if self._last is not None:
            self.path_length += math.hypot(p.x - self._last[0], p.y - self._last[1])
        self._last = (p.x, p.y)

    def rebuild_row(self, map_name, run_name):
        return [map_name, run_name, len(self.builds), percentile(self.builds, 0.5),
                percentile(self.builds, 0.95), max(self.builds, default=float("nan")),
                MAP_UPDATE_PERIOD, percentile(self.cpu, 0.5), percentile(self.cpu, 0.95),
                max(self.cpu, default=float("nan"))]


def goals_mission(spec, out_dir):
    import rospy

    from diff_drive_nav.rostest_fixture import controller_mission, localisation_mission

    rospy.init_node("bench_exploration")
    mapping = spec["mode"] == "mapping"
    # With the localizer, the truth is within the controller's tolerance plus its error (5 cm).
    runner = localisation_mission(0.05, 0.02) if mapping else controller_mission()
    watch = Watch()
    if not runner.wait_until_ready():
        print(f"{spec['map']} {spec['mode']}: the system did not come up", flush=True)
        return
    rows = []
    for index, goal in enumerate(spec["goals"]):
        result = runner.go_to(*goal)
        print(f"{spec['map']} {spec['mode']}: {result.summary()}", flush=True)
        rows.append([spec["map"], spec["mode"], index] + list(goal) + [
            result.planned, result.reached, result.plan_length, result.time_to_goal,
            runner.collisions, result.reason])
    append(out_dir, "exploration_goals", GOAL_COLUMNS, rows)
    # The known map's builds (the first one, and those on the controller's obstacle layers) are
    # the baseline of the rebuilds on a growing map.
    append(out_dir, "exploration_rebuilds", REBUILD_COLUMNS,
           [watch.rebuild_row(spec["map"], "goals, unknown terrain" if mapping
                              else "goals, known map")])


def explore_mission(spec, out_dir):
    import rospy
    from nav_msgs.msg import OccupancyGrid
    from std_msgs.msg import String

    from diff_drive_nav.exploration_check import agreement, mapped_share
    from diff_drive_nav.mission import Mission

    rospy.init_node("bench_exploration")
    runner = Mission(max_linear_speed=rospy.get_param("max_linear_speed", 0.5))
    watch = Watch()
    state = {"text": ""}
    rospy.Subscriber("/explorer/state", String, lambda msg: state.update(text=msg.data))
    if not runner.wait_until_ready():
        print(f"{spec['map']} explore: the system did not come up", flush=True)
        return
    begin = rospy.get_rostime()
    deadline = begin + rospy.Duration(spec.get("timeout", EXPLORATION_TIMEOUT))
    while (not rospy.is_shutdown() and rospy.get_rostime() < deadline
           and not state["text"].startswith(("done", "failed"))):
        rospy.sleep(0.5)
    elapsed = (rospy.get_rostime() - begin).to_sec()
    finished = state["text"].startswith("done")
    start = spec["start"]
    x, y, _ = runner.pose()
    maps = wait_for_maps(f"{spec['map']} explore")
    share = reachable = agree = known = saved_agree = float("nan")
    if len(maps) == 2:
        share, reachable = mapped_share(maps["/map"], maps["/sim_world"], start)
        agree, known = agreement(maps["/map"], maps["/sim_world"])
    saved = spec["map_file"] + ".yaml"
    if os.path.exists(saved) and "/sim_world" in maps:
        # The saved file, loaded back by map_publisher, against the true map.
        from roslib.packages import find_node
        process = subprocess.Popen([find_node("diff_drive_nav", "map_publisher")[0],
                                    f"_map_file:={saved}", "map:=/bench_saved_map",
                                    "map_metadata:=/bench_saved_map_metadata",
                                    "static_map:=/bench_saved_map_static",
                                    "__name:=bench_saved_map"])
        try:
            saved_map = rospy.wait_for_message("/bench_saved_map", OccupancyGrid, 30.0)
            saved_agree, _ = agreement(saved_map, maps["/sim_world"])
        except rospy.ROSException:
            print(f"{spec['map']} explore: the saved map did not load", flush=True)
        finally:
            process.terminate()
            process.wait(10)
    distance = math.hypot(x - start[0], y - start[1])
    append(out_dir, "exploration", EXPLORE_COLUMNS, [[
        spec["map"], finished, state["text"], elapsed, watch.path_length, share, reachable,
        agree, known, saved_agree, "returned to the start" in state["text"], distance,
        runner.collisions]])
    append(out_dir, "exploration_rebuilds", REBUILD_COLUMNS,
           [watch.rebuild_row(spec["map"], "explore")])
    print(f"{spec['map']} explore: {state['text']}; {elapsed:.0f} s, {watch.path_length:.1f} m "
          f"driven, {100 * share:.2f} % of the reachable free area mapped, {100 * agree:.2f} % "
          f"agreement ({100 * saved_agree:.2f} % for the saved file), {distance:.3f} m from the "
          f"start, {runner.collisions} collisions", flush=True)


def mission(spec, out_dir):
    """In the child process: the exploration or the goals, as spec's mode says."""
    (explore_mission if spec["mode"] == "explore" else goals_mission)(spec, out_dir)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--maps", nargs="+", help="run only these maps (by name)")
    parser.add_argument("--real-time-factor", type=float, default=2.0,
                        help="simulated seconds per wall second (1 on a loaded machine)")
    parser.add_argument("--no-explore", action="store_true")
    parser.add_argument("--no-goals", action="store_true")
    parser.add_argument("--explore-maps", nargs="+", default=EXPLORE_MAPS,
                        help=f"explore these maps (default {' '.join(EXPLORE_MAPS)})")
    parser.add_argument("--exploration-timeout", type=float, default=EXPLORATION_TIMEOUT,
                        help="simulated seconds an exploration may take before it is measured "
                             "as it stands (not finished)")
    args = parse_arguments(parser, mission, benchmark_dir=True)
    folder = tempfile.mkdtemp(prefix="bench_exploration_")
    for name, map_path, start, goals in SCENARIOS:
        if (args.maps and name not in args.maps) or (args.quick and name != "default"):
            continue
        map_file = scenario_map_file(args.benchmark_dir, map_path)
        plain = [goal for goal in goals if len(goal) == 3]  # no preemptions
        if not args.no_goals:
            for mode in ("truth", "mapping"):
                begin = time.monotonic()
                run(f"{name}_{mode}", map_file, start, [f"localization:={mode}"],
                    {"map": name, "mode": mode, "goals": plain}, args.csv, args.real_time_factor)
                print(f"{name} {mode}: {time.monotonic() - begin:.0f} s wall", flush=True)
        if not args.no_explore and name in args.explore_maps:
            begin = time.monotonic()
            base = os.path.join(folder, name)
            run(f"{name}_explore", map_file, start,
                ["localization:=mapping", "explore:=true", f"explore_map_file:={base}"],
                {"map": name, "mode": "explore", "start": start[:2], "map_file": base,
                 "timeout": args.exploration_timeout}, args.csv,
                args.real_time_factor)
            print(f"{name} explore: {time.monotonic() - begin:.0f} s wall", flush=True)
    shutil.rmtree(folder, ignore_errors=True)


if __name__ == "__main__":
    main()
