#!/usr/bin/env python3
"""Localisation benchmark: the localizer against the simulator's ground truth.

    bench/bench_localization.py [--csv OUT_DIR] [--quick]

Each scenario starts launch/sim.launch (use_sim_time, real_time_factor 2, the package's default
map) with a ROS master of its own on a free port, with localization:=localize (the demo's tour
of goals) or localization:=mapping (a tour that only ever aims at space the robot has seen),
at the simulator's default odometry noise and at 5 x that noise plus a 1 % wheel-radius error.
Along the tour every ~pose of the localizer and every /odom pose is compared with the true
pose at its stamp (diff_drive_nav.localization_watch): RMS / worst position error and worst
heading error of the localizer, against raw odometry's in the same run. Also the processing time
per scan (the node's own measurement, ~state match_time, at the simulator's 360 beams) and, for
mapping, the built map against the true one (/sim_world): the share of the true map's free
cells it knows, and the agreement (occupied or not) on the cells it knows. Rows go to
OUT_DIR/localization.csv, a summary to stdout. Measures; asserts nothing. --quick runs the two
default-noise scenarios only. Needs the workspace's setup.bash sourced (scripts/bench does it).
"""
import argparse
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sim_run import (append_rows, parse_arguments, percentile, run_in_simulation,  # noqa: E402
                     start_arguments, wait_for_maps)

# The simulator's default encoder noise (config/simulator.yaml) [rad per sqrt(rad)].
DEFAULT_ENCODER_NOISE = 0.005
DEMO_TOUR = [[8.5, 6.5, 1.5708], [2.5, 7.0, 3.1416], [1.0, 1.0, 0.0]]
# Mapping: each goal lies in space seen from the previous one, through every door of the
# default map and back; the planner may cross unknown cells (localization_mapping_params.yaml).
MAPPING_TOUR = [[3.6, 2.5, 0.0], [6.0, 2.5, 0.0], [8.5, 3.3, 1.5708], [8.5, 5.2, 1.5708],
                [8.5, 6.5, 3.1416], [4.8, 6.5, 3.1416], [3.0, 6.5, -1.5708],
                [3.0, 5.2, -1.5708], [3.0, 3.8, -1.5708], [1.0, 1.0, 0.0]]
NOISY = {"encoder_noise": 5 * DEFAULT_ENCODER_NOISE, "wheel_radius_error": 0.01}
SCENARIOS = [
    ("localize", "localize", {}, DEMO_TOUR),
    ("localize_noisy", "localize", NOISY, DEMO_TOUR),
    ("mapping", "mapping", {}, MAPPING_TOUR),
    ("mapping_noisy", "mapping", NOISY, MAPPING_TOUR),
]
COLUMNS = ["scenario", "mode", "encoder_noise", "wheel_radius_error", "goals", "reached",
           "poses", "loc_rms", "loc_worst", "loc_heading_worst", "odom_rms", "odom_worst",
           "odom_heading_worst", "scans", "time_median", "time_p95", "time_max", "searches",
           "lost", "map_known", "map_seen", "map_agreement"]
START = [1.0, 1.0, 0.0]
MISSION_TIMEOUT = 900.0
OCCUPIED = 65


def run_scenario(name, mode, noise, goals, out_dir):
    arguments = [f"localization:={mode}"] + start_arguments(START, 2.0)
    arguments += [f"{key}:={value}" for key, value in noise.items()]
    if mode == "mapping":
        arguments.append("params_overlay:=" + os.path.join(os.path.dirname(
            os.path.abspath(__file__)), "localization_mapping_params.yaml"))
    spec = {"scenario": name, "mode": mode, "goals": goals,
            "encoder_noise": noise.get("encoder_noise", DEFAULT_ENCODER_NOISE),
            "wheel_radius_error": noise.get("wheel_radius_error", 0.0)}
    run_in_simulation(name, __file__, spec, out_dir, f"localization_{name}.log", arguments,
                      MISSION_TIMEOUT)


def mission(spec, out_dir):
    """In the child process: the tour, the watch, the map comparison; one CSV row."""
    import rospy

    from diff_drive_nav.localization_watch import LocalizationWatch, compare_maps
    from diff_drive_nav.rostest_fixture import localisation_mission

    rospy.init_node("bench_localization")
    # The controller stops on its own pose: the truth is within its tolerance plus the
    # localisation error, which is what is measured here (5 cm: the required worst bound).
    runner = localisation_mission(0.05, 0.02)
    watch = LocalizationWatch()
    name = spec["scenario"]
    if not runner.wait_until_ready() or not watch.wait_for_state("tracking", 60.0):
        print(f"{name}: the system did not come up", flush=True)
        return
    watch.start()
    reached = 0
    for goal in spec["goals"]:
        result = runner.go_to(*goal)
        print(f"{name}: {result.summary()}", flush=True)
        reached += result.reached
    known = seen = agreement = float("nan")
    if spec["mode"] == "mapping":
        maps = wait_for_maps(name)
        if len(maps) == 2:
            known, seen, agreement = compare_maps(maps["/map"], maps["/sim_world"], OCCUPIED)
    times = watch.match_times
    loc, odom = watch.localizer, watch.odometry
    row = [name, spec["mode"], spec["encoder_noise"], spec["wheel_radius_error"],
           len(spec["goals"]), reached, loc.count(), loc.rms(), loc.worst(),
           loc.worst_heading(), odom.rms(), odom.worst(), odom.worst_heading(), len(times),
           percentile(times, 0.5), percentile(times, 0.95), max(times, default=float("nan")),
           watch.searches, int("lost" in watch.states_seen), known, seen, agreement]
    append_rows(os.path.join(out_dir, "localization.csv"), COLUMNS, [row])
    print(f"{name}: {loc.summary('localizer')}; {odom.summary('odometry')}; processing per "
          f"scan median {1000 * percentile(times, 0.5):.2f} ms, p95 "
          f"{1000 * percentile(times, 0.95):.2f} ms"
          + (f"; map: {known} cells known, {100 * seen:.1f} % of the free cells seen, "
             f"{100 * agreement:.2f} % agree" if spec["mode"] == "mapping" else ""), flush=True)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--only", help="run this scenario only")
    args = parse_arguments(parser, mission)
    for name, mode, noise, goals in SCENARIOS:
        if (args.quick and noise) or (args.only and name != args.only):
            continue
        begin = time.monotonic()
        run_scenario(name, mode, noise, goals, args.csv)
        print(f"{name}: {time.monotonic() - begin:.0f} s wall", flush=True)


if __name__ == "__main__":
    main()
