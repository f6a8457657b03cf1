#!/usr/bin/env python3
"""End-to-end benchmark: the whole simulated system on the three map_server maps.

    bench/bench_end_to_end.py --benchmark-dir DIR [--csv OUT_DIR] [--quick]
        [--real-time-factor F ...] [--maps NAME ...]

For each map (the three map_server maps and the package's default map) and each
real_time_factor (default 2) it starts launch/sim.launch (use_sim_time) with a ROS master
of its own on a free port, so it never meets another roscore on the machine, then sends a
fixed list of goals as move_base action goals through diff_drive_nav.mission (the module the
demo and the end-to-end tests use) and records, per goal: reached or not, plan length, time to
goal (simulated), final errors, collisions, the peak |dv/dt| of the true speed (over 0.25 s of
simulated time), the largest distance of the true pose from the trajectory, the wall time
the goal took (time to goal over it: the real_time_factor the machine delivered), the turns in
place the plan asks for and turn_bound, a lower bound on the time to goal with them (see
turn_bound()). A goal written
[x1, y1, yaw1, x2, y2, yaw2] is a preemption: the first is sent, and once the robot is under
way the second replaces it (the row is the second's). Rows go to OUT_DIR/end_to_end.csv.
Measures; asserts nothing. --quick sends only each map's first goal. Needs the workspace's
setup.bash sourced (scripts/bench does it).
"""
import argparse
import math
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sim_run import CsvFile, parse_arguments, run_in_simulation, start_arguments  # noqa: E402

# Start pose and goals [x, y, yaw] per map: the end-to-end tests' goals, then back to the start.
# The depot's points keep 0.8 m from every wall (chosen from the map's distance transform).
SCENARIOS = [
    ("turtlebot3_world", "turtlebot3_world/map.yaml", [-2.0, -0.5, 0.0],
     [[-2.3, 0.3, 1.5708], [0.55, 0.55, 0.0], [0.55, -1.65, -1.5708], [-2.0, -0.5, 0.0]]),
    ("willow", "willow/willow-2010-02-18-0.10.yaml", [28.0, 10.0, 0.0],
     [[26.5, 9.0, 3.1416], [31.3, 26.1, 1.5708], [28.0, 10.0, 0.0]]),
    ("nav2_depot", "nav2_depot/depot.yaml", [20.0, 8.5, 0.0],
     [[12.0, 1.1, 3.1416], [6.8, 14.4, 1.5708], [1.1, 1.1, 3.1416], [29.3, 1.1, 0.0],
      [29.3, 14.4, 1.5708], [20.0, 8.5, 0.0]]),
    # The package's map (a path without a directory: under the package's maps/): the goals of
    # test/end_to_end_default.test, then two preemptions: a new goal ahead while under way
    # (handed over from the moving reference) and one behind (the robot has to brake).
    ("default", "default.yaml", [1.0, 1.0, 0.0],
     [[0.5, 1.6, 3.1416], [8.5, 2.5, 0.0], [3.0, 6.5, 1.5708], [1.0, 1.0, 0.0],
      [8.5, 2.5, 0.0, 8.5, 4.0, 1.5708], [3.0, 6.5, 1.5708, 1.0, 1.0, 0.0]]),
]
COLUMNS = ["map", "goal", "x", "y", "yaw", "planned", "reached", "plan_length", "bound",
           "time_to_goal", "position_error", "heading_error", "collisions", "reason",
           "real_time_factor", "preempted", "peak_acceleration", "trail_deviation", "wall_time",
           "start_turn", "final_turn", "turn_bound"]
# Speed at which the robot counts as under way before a preempting goal is sent [m/s].
UNDER_WAY_SPEED = 0.3
# Wall-clock limit for one map's mission, on top of what Mission.go_to bounds itself [s].
MISSION_TIMEOUT = 900.0


def rest_to_rest_time(distance, speed, acceleration):
    """The fastest rest-to-rest move over distance at a speed and an acceleration limit [s]."""
    if distance >= speed * speed / acceleration:
        return distance / speed + speed / acceleration
    return 2.0 * math.sqrt(distance / acceleration)


def turn_bound(result, limits):
    """A lower bound on the time to goal [s]: the plan driven at max_linear_speed with the
    trajectory's acceleration ramps, plus the time-optimal turns in place it asks for (the start
    turn only beyond the controller's start_turn_threshold: below it the robot turns while it
    drives; a preempting goal hands over without one). Corners and the settling are left out."""
    bound = rest_to_rest_time(result.plan_length, limits["speed"], limits["acceleration"])
    turns = [result.final_turn]
    if result.start_turn > limits["start_turn_threshold"]:
        turns.append(result.start_turn)
    return bound + sum(rest_to_rest_time(turn, limits["yaw_rate"], limits["yaw_acceleration"])
                       for turn in turns)


def motion_limits(speed):
    """The limits turn_bound() uses, from the launch's parameters."""
    import rospy

    return {"speed": speed,
            "acceleration": rospy.get_param("/trajectory_generator/max_acceleration", 0.5),
            "yaw_rate": rospy.get_param("max_angular_speed", 2.0),
            "yaw_acceleration": rospy.get_param("/controller/max_angular_acceleration", 4.0),
            "start_turn_threshold": rospy.get_param("/controller/start_turn_threshold", 0.5)}


def run_map(name, map_file, start, goals, out_dir, real_time_factor=2.0):
    """Starts the simulation for one map, runs its mission in a child process, stops both."""
    spec = {"map": name, "goals": goals, "real_time_factor": real_time_factor}
    run_in_simulation(name, __file__, spec, out_dir, f"end_to_end_{name}.log",
                      [f"map:={map_file}"] + start_arguments(start, real_time_factor),
                      MISSION_TIMEOUT)


def scenario_map_file(benchmark_dir, map_path):
    """The file of a scenario's map: a path without a directory is under the package's maps/,
    one with a directory under the benchmark folder's mapserver/."""
    if os.path.dirname(map_path):
        return os.path.join(os.path.abspath(benchmark_dir), "mapserver", map_path)
    return os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "maps",
                        map_path)


def mission(spec, out_dir):
    """In the child process: one map's goals through diff_drive_nav.mission."""
    import rospy
    from diff_drive_nav.rostest_fixture import controller_mission

    rospy.init_node("bench_end_to_end")
    runner = controller_mission()
    speed = runner.max_linear_speed
    limits = motion_limits(speed)
    with CsvFile(os.path.join(out_dir, "end_to_end.csv"), COLUMNS) as out:
        if not runner.wait_until_ready():
            print(f"{spec['map']}: the system did not come up", flush=True)
            return
        for index, goal in enumerate(spec["goals"]):
            preempted = len(goal) == 6
            if preempted:
                runner.send_goal(*goal[:3])
                if not runner.wait_until_moving(UNDER_WAY_SPEED, 60.0):
                    print(f"{spec['map']}: not under way to {goal[:3]}", flush=True)
                goal = goal[3:]
            begin = time.monotonic()
            result = runner.go_to(*goal)
            if preempted:
                result.start_turn = 0.0  # handed over from the moving reference
            wall = time.monotonic() - begin  # simulated / wall: the factor delivered
            print(f"{spec['map']}: {result.summary()}, peak |dv/dt| "
                  f"{result.max_acceleration:.2f} m/s^2", flush=True)
            out.write([spec["map"], index] + list(goal) + [
                result.planned, result.reached, result.plan_length,
                result.plan_length / speed, result.time_to_goal, result.position_error,
                result.heading_error, runner.collisions, result.reason,
                spec.get("real_time_factor", 2.0), preempted, result.max_acceleration,
                result.max_trail_deviation, wall, result.start_turn, result.final_turn,
                turn_bound(result, limits) if result.planned else float("nan")])


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--real-time-factor", type=float, nargs="+", default=[2.0])
    parser.add_argument("--maps", nargs="+", help="run only these maps (by name)")
    args = parse_arguments(parser, mission, benchmark_dir=True)
    for factor in args.real_time_factor:
        for name, map_path, start, goals in SCENARIOS:
            if args.maps and name not in args.maps:
                continue
            begin = time.monotonic()
            run_map(name, scenario_map_file(args.benchmark_dir, map_path), start,
                    goals[:1] if args.quick else goals, args.csv, factor)
            print(f"{name} at real_time_factor {factor:g}: {time.monotonic() - begin:.0f} s wall",
                  flush=True)


if __name__ == "__main__":
    main()
