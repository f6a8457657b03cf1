#!/usr/bin/env python3
"""CPU use of each node of the running system at its default rate, in real time.

    bench/bench_node_cpu.py [--map MAP_YAML --start X Y THETA --goal X Y YAW ...]

Starts launch/sim.launch (real time, no rviz) with a ROS master of its own on a free port,
drives the robot through a tour of goals with diff_drive_nav.mission, and reads each node's
user + system CPU time from /proc/<pid>/stat at the start and the end of the tour. Prints, per
node, its share of one core over the tour's wall time; the whole system's share comes last as
the baseline the nodes add up to. Measures; asserts nothing. Needs the workspace's setup.bash
sourced. Default: the package's map and the demo's tour.
"""
import argparse
import os
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sim_run import free_port  # noqa: E402

NODES = ["map_publisher", "prm_planner", "trajectory_generator", "controller", "motor_driver",
         "simulator", "robot_state_publisher"]
DEFAULT_GOALS = [[8.5, 6.5, 1.5708], [2.5, 7.0, 3.1416], [1.0, 1.0, 0.0]]
CLOCK_TICKS = os.sysconf("SC_CLK_TCK")


def node_pids():
    """pid of each running node, found by the __name:= argument roslaunch gives it."""
    pids = {}
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open(f"/proc/{entry}/cmdline", "rb") as cmdline:
                arguments = cmdline.read().split(b"\0")
        except OSError:
            continue
        for node in NODES:
            if f"__name:={node}".encode() in arguments:
                pids[node] = int(entry)
    return pids


def cpu_seconds(pid):
    """User + system CPU time of a process [s]."""
    with open(f"/proc/{pid}/stat") as stat:
        fields = stat.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / CLOCK_TICKS


def parse_arguments():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--map", default="")
    parser.add_argument("--start", nargs=3, type=float, default=[1.0, 1.0, 0.0])
    parser.add_argument("--goal", nargs=3, type=float, action="append")
    return parser.parse_args()


def main():
    options = parse_arguments()
    goals = options.goal or DEFAULT_GOALS
    port = free_port()
    os.environ["ROS_MASTER_URI"] = f"http://127.0.0.1:{port}"
    arguments = [f"x:={options.start[0]}", f"y:={options.start[1]}", f"theta:={options.start[2]}"]
    if options.map:
        arguments.append(f"map:={options.map}")
    launch = subprocess.Popen(["roslaunch", "-p", str(port), "diff_drive_nav", "sim.launch"]
                              + arguments, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                              start_new_session=True)
    try:
        import rospy
        from diff_drive_nav.mission import Mission

        rospy.init_node("bench_node_cpu", disable_signals=True)
        mission = Mission()
        if not mission.wait_until_ready():
            print("bench_node_cpu: the system did not come up")
            return 1
        pids = node_pids()
        start_cpu = {node: cpu_seconds(pid) for node, pid in pids.items()}
        start_wall = time.monotonic()
        results = [mission.go_to(*goal) for goal in goals]
        wall = time.monotonic() - start_wall
        shares = {node: (cpu_seconds(pid) - start_cpu[node]) / wall for node, pid in pids.items()}
        print(f"tour: {sum(r.reached for r in results)}/{len(results)} goals reached, "
              f"{wall:.1f} s wall, {os.cpu_count()} cores")
        print("| node | CPU (share of one core) |")
        print("|---|---|")
        for node in NODES:
            print(f"| {node} | {100.0 * shares[node]:.1f} % |" if node in shares
                  else f"| {node} | not running |")
        print(f"| all nodes | {100.0 * sum(shares.values()):.1f} % |")
        return 0
    finally:
        os.killpg(launch.pid, signal.SIGINT)
        try:
            launch.wait(timeout=20)
        except subprocess.TimeoutExpired:
            os.killpg(launch.pid, signal.SIGKILL)


if __name__ == "__main__":
    sys.exit(main())
