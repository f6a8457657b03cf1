"""The simulation around one benchmark mission, shared by the bench/ scripts that drive it.

run_in_simulation() starts launch/sim.launch (use_sim_time) with a ROS master of its own on a
free port, so it never meets another roscore on the machine, waits until the launch has set
/use_sim_time, runs the mission (`SCRIPT --mission SPEC --csv OUT_DIR`) in a child process
against that master, then stops the launch. parse_arguments() is the other end: the script's
command line, which in the child process runs the mission. CsvFile and percentile() are what the
missions record with.
"""
import argparse
import csv
import json
import os
import random
import signal
import socket
import subprocess
import sys
import time
import xmlrpc.client

# How long the launch may take to bring up its master and parameters [s].
LAUNCH_TIMEOUT = 60.0
SHUTDOWN_TIMEOUT = 20.0
SIM_LAUNCH = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                          "launch", "sim.launch")


def free_port():
    """A free TCP port for a ROS master, below the kernel's ephemeral range: a port the kernel
    hands out itself (port 0) may go, before the master binds it, to the XML-RPC server of some
    other node on the machine (every ROS node binds one that way), and the launch would then
    talk to that node as its master ("getParam: unknown method name")."""
    try:
        with open("/proc/sys/net/ipv4/ip_local_port_range") as ports:
            ephemeral = int(ports.read().split()[0])
    except (OSError, ValueError, IndexError):
        ephemeral = 32768
    low = 10000
    for _ in range(100):
        port = random.randrange(low, max(low + 1, ephemeral))
        with socket.socket() as probe:
            try:
                probe.bind(("127.0.0.1", port))
            except OSError:
                continue  # taken
            return port
    raise RuntimeError(f"no free port in [{low}, {ephemeral}) after 100 tries")


def start_arguments(start, real_time_factor):
    """sim.launch's arguments for simulated time at real_time_factor from start [x, y, yaw]."""
    return ["use_sim_time:=true", f"real_time_factor:={real_time_factor}",
            f"x:={start[0]}", f"y:={start[1]}", f"theta:={start[2]}"]


def run_in_simulation(name, script, spec, out_dir, log_name, arguments, mission_timeout,
                      extra_env=None):
    """Runs `script --mission json(spec) --csv out_dir` against sim.launch started with
    arguments (its output in out_dir/log_name); gives up, saying why, when the launch sets no
    /use_sim_time within LAUNCH_TIMEOUT or the mission takes more than mission_timeout [s]."""
    env = dict(os.environ, ROS_MASTER_URI=f"http://127.0.0.1:{free_port()}", **(extra_env or {}))
    port = env["ROS_MASTER_URI"].rsplit(":", 1)[1]
    log = open(os.path.join(out_dir, log_name), "w")
    launch = subprocess.Popen(["roslaunch", "-p", port, SIM_LAUNCH] + arguments, env=env,
                              stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
    try:
        # rospy reads /use_sim_time once, in init_node: the mission must not start before the
        # launch has set it, or it would measure in wall-clock time.
        if not wait_for_parameter(env["ROS_MASTER_URI"], "/use_sim_time", LAUNCH_TIMEOUT):
            print(f"{name}: no /use_sim_time within {LAUNCH_TIMEOUT:.0f} s", flush=True)
            return
        subprocess.run([sys.executable, os.path.abspath(script), "--mission", json.dumps(spec),
                        "--csv", out_dir], env=env, timeout=mission_timeout, check=False)
    except subprocess.TimeoutExpired:
        print(f"{name}: mission timed out after {mission_timeout:.0f} s", flush=True)
    finally:
        stop(launch)
        log.close()


def wait_for_parameter(master_uri, name, timeout):
    """True once the master at master_uri holds the parameter; False after timeout [s]."""
    master = xmlrpc.client.ServerProxy(master_uri)
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        try:
            code, _, _ = master.getParam("/bench_end_to_end", name)
            if code == 1:
                return True
        except (ConnectionError, OSError):
            pass  # the master is not up yet
        except xmlrpc.client.Fault as fault:
            print(f"{master_uri} is not a ROS master: {fault.faultString}", flush=True)
            return False
        time.sleep(0.5)
    return False


def stop(process):
    """SIGINT to roslaunch (it stops its nodes and master), SIGKILL to its group if it hangs."""
    if process.poll() is not None:
        return
    process.send_signal(signal.SIGINT)
    try:
        process.wait(SHUTDOWN_TIMEOUT)
    except subprocess.TimeoutExpired:
        os.killpg(process.pid, signal.SIGKILL)
        process.wait()


def parse_arguments(parser, mission, benchmark_dir=False):
    """Adds --csv OUT_DIR, the hidden --mission SPEC (of run_in_simulation's child process) and,
    with benchmark_dir, a required --benchmark-dir DIR to parser and parses the command line. In
    the child process, runs mission(spec, out_dir) and exits; otherwise returns the arguments."""
    parser.add_argument("--csv", default=".")
    parser.add_argument("--mission", help=argparse.SUPPRESS)
    if benchmark_dir:
        parser.add_argument("--benchmark-dir", help="the shared/benchmark folder")
    args = parser.parse_args()
    if args.mission:
        mission(json.loads(args.mission), args.csv)
        sys.exit(0)
    if benchmark_dir and not args.benchmark_dir:
        parser.error("--benchmark-dir is required")
    return args


class CsvFile:
    """Rows appended to a benchmark's CSV file, so that its runs add up in one file: the header
    (columns) first when the file is new; each row is on disk at once, so a run cut short keeps
    what it measured."""

    def __init__(self, path, columns):
        new_file = not os.path.exists(path)
        self._stream = open(path, "a", newline="")
        self._writer = csv.writer(self._stream)
        if new_file:
            self.write(columns)

    def write(self, row):
        self._writer.writerow(row)
        self._stream.flush()

    def __enter__(self):
        return self

    def __exit__(self, *_):
        self._stream.close()


def append_rows(path, columns, rows):
    """Appends rows to the CSV file at path (CsvFile)."""
    with CsvFile(path, columns) as out:
        for row in rows:
            out.write(row)


def percentile(values, fraction):
    """The value at fraction (0..1) of the sorted values (the nearest rank); nan for none."""
    if not values:
        return float("nan")
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, int(round(fraction * (len(ordered) - 1))))]


def wait_for_maps(label, topics=("/map", "/sim_world"), timeout=30.0):
    """In a mission: the next OccupancyGrid of each topic (by default the mapped /map and the
    simulator's true /sim_world), those that came within timeout [s]; says which did not."""
    import rospy
    from nav_msgs.msg import OccupancyGrid

    maps = {}
    for topic in topics:
        try:
            maps[topic] = rospy.wait_for_message(topic, OccupancyGrid, timeout)
        except rospy.ROSException:
            print(f"{label}: no {topic}", flush=True)
    return maps
