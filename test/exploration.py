#!/usr/bin/env python3
"""Rostest of a complete exploration of the default map, through the real topics.

sim.launch explore:=true with the localizer in mapping mode (started by the .test file, so that
the test can replace it afterwards): the explorer drives to frontiers until none is left,
returns to the start and saves the map through the localizer's ~save_map. Asserted:
- the explorer reports done, returned to the start and the map saved; the robot's true pose is
  back at the start (the controller's tolerance plus the localisation's error bound);
- no collision;
- the built map knows >= 95 % of the true map's free area reachable from the start as free,
  and agrees with the true map on >= 97 % of the cells it knows;
then, on the saved map as a known map:
- map_publisher loads the saved file back as the map the localizer published, cell for cell;
- with the mapping localizer replaced by one localising on that map (published by
  map_publisher on /map), a goal in the farthest room is reached without collision.
Every wait is bounded (simulated time).
"""
import math
import os
import subprocess
import threading
import unittest

import rospy
import rostest
import yaml
from nav_msgs.msg import OccupancyGrid
from roslib.packages import find_node
from rospkg import RosPack
from std_msgs.msg import String

from diff_drive_nav.exploration_check import agreement, mapped_share
from diff_drive_nav.localization_watch import LocalizationWatch
from diff_drive_nav.mission import Mission

MIN_MAPPED_SHARE = 0.95  # share of the reachable free area
MIN_AGREEMENT = 0.97  # the localisation's bound for a built map
WORST_POSITION = 0.05  # the localizer's error bound [m]
WORST_HEADING = math.radians(1.0)
EXPLORATION_TIMEOUT = 600.0  # [s of simulated time]
TIMEOUT = 30.0  # [s]


def executable(name):
    """The package's executable (not through rosrun, whose search walks the whole package)."""
    found = find_node("diff_drive_nav", name)
    assert found, f"no executable {name} in diff_drive_nav"
    return found[0]


def wait_until(condition, timeout):
    deadline = rospy.get_rostime() + rospy.Duration(timeout)
    while not rospy.is_shutdown() and rospy.get_rostime() < deadline:
        if condition():
            return True
        rospy.sleep(0.05)
    return condition()


class Inbox:
    """The latest message on a topic."""

    def __init__(self, topic, kind):
        self.lock = threading.Lock()
        self.msg = None
        self.subscriber = rospy.Subscriber(topic, kind, self._on)

    def _on(self, msg):
        with self.lock:
            self.msg = msg

    def latest(self):
        with self.lock:
            return self.msg


def same_map(expected, actual):
    e, a = expected.info, actual.info
    return ((a.width, a.height) == (e.width, e.height)
            and abs(a.resolution - e.resolution) < 1e-7
            and abs(a.origin.position.x - e.origin.position.x) < 1e-6
            and abs(a.origin.position.y - e.origin.position.y) < 1e-6
            and list(actual.data) == list(expected.data))


class Exploration(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("exploration_test")
        cls.mission = Mission(
            max_linear_speed=rospy.get_param("max_linear_speed", 0.5),
            xy_tolerance=rospy.get_param("/controller/xy_tolerance", 0.02) + WORST_POSITION,
            yaw_tolerance=rospy.get_param("/controller/yaw_tolerance", 0.03) + WORST_HEADING)
        cls.start = rospy.get_param("~start")
        cls.map_file = rospy.get_param("/explorer/map_file")
        cls.state = Inbox("/explorer/state", String)
        cls.built = Inbox("/map", OccupancyGrid)
        cls.truth = Inbox("/sim_world", OccupancyGrid)
        cls.processes = []
        # The mapping localizer against the truth, logged (its drift decides the return).
        cls.mapping_watch = LocalizationWatch("/localizer")
        cls.mapping_watch.start()
        assert cls.mission.wait_until_ready(), "no ground truth or planner map within 60 s"

    @classmethod
    def tearDownClass(cls):
        for process in cls.processes:
            process.terminate()
            process.wait(10)
        for extension in (".yaml", ".pgm"):
            if os.path.exists(cls.map_file + extension):
                os.remove(cls.map_file + extension)

    def spawn(self, *args):
        process = subprocess.Popen(list(args))
        self.processes.append(process)
        return process

    def test_1_explores_returns_and_saves(self):
        def finished():
            msg = self.state.latest()
            return msg is not None and msg.data.startswith(("done", "failed"))

        started = rospy.get_rostime()
        self.assertTrue(wait_until(finished, EXPLORATION_TIMEOUT),
                        f"exploration not finished within {EXPLORATION_TIMEOUT} s: "
                        f"{self.state.latest().data if self.state.latest() else 'no state'}")
        text = self.state.latest().data
        rospy.loginfo(f"explorer after {(rospy.get_rostime() - started).to_sec():.0f} s: {text}")
        errors = self.mapping_watch.localizer
        rospy.loginfo(errors.summary("mapping localizer") +
                      (f", worst at the true pose ({errors.worst_at[0]:.2f}, "
                       f"{errors.worst_at[1]:.2f}), estimate - truth ({errors.worst_offset[0]:.3f}, "
                       f"{errors.worst_offset[1]:.3f}) m" if errors.worst_at else ""))
        # Where and when the error grew: "t: (true x, y) dx dy" [s, m, cm] once a second.
        rospy.loginfo(f"mapping localizer's error over time: {errors.trace_text()}")
        self.assertTrue(text.startswith("done"), text)
        self.assertIn("returned to the start", text)
        self.assertIn("map saved: " + self.map_file + ".yaml", text)
        self.assertEqual(self.mission.collisions, 0, "the simulator reported a collision")
        x, y, _ = self.mission.pose()
        away = math.hypot(x - self.start[0], y - self.start[1])
        rospy.loginfo(f"true pose at the end ({x:.3f}, {y:.3f}): {100 * away:.1f} cm from the start")
        self.assertLess(away, self.mission.xy_tolerance, f"not back at the start: ({x:.3f}, {y:.3f})")

        self.assertTrue(wait_until(lambda: self.truth.latest() is not None, TIMEOUT))
        built, truth = self.built.latest(), self.truth.latest()
        share, reachable = mapped_share(built, truth, self.start)
        agree, known = agreement(built, truth)
        rospy.loginfo(f"mapped {100 * share:.2f} % of the {reachable} reachable free cells; "
                      f"{100 * agree:.2f} % of {known} known cells agree with the true map")
        self.assertGreaterEqual(share, MIN_MAPPED_SHARE)
        self.assertGreaterEqual(agree, MIN_AGREEMENT)

    def test_2_saved_map_is_a_known_map_to_navigate_on(self):
        yaml_file = self.map_file + ".yaml"
        self.assertTrue(os.path.exists(yaml_file), f"{yaml_file} not written")
        explored = self.built.latest()
        # map_publisher loads the file back as the map the localizer built.
        saved = Inbox("/saved_map", OccupancyGrid)
        self.spawn(executable("map_publisher"), f"_map_file:={yaml_file}", "map:=/saved_map",
                   "map_metadata:=/saved_map_metadata", "static_map:=/saved_map_static",
                   "__name:=saved_map_check")
        self.assertTrue(wait_until(lambda: saved.latest() is not None, TIMEOUT),
                        "map_publisher published nothing of the saved map")
        self.assertTrue(same_map(explored, saved.latest()),
                        "the saved map does not load back as the explored one")

        # Replace the mapping localizer by one localising on the saved map, which map_publisher
        # publishes on /map for the planner, the controller and the localizer.
        subprocess.run(["rosnode", "kill", "/localizer"], check=True, timeout=30)
        self.assertTrue(wait_until(
            lambda: "/localizer" not in subprocess.run(["rosnode", "list"], capture_output=True,
                                                       text=True, timeout=30).stdout.split(),
            TIMEOUT), "the mapping localizer is still running")
        x, y, yaw = self.mission.pose()
        config = os.path.join(RosPack().get_path("diff_drive_nav"), "config", "localizer.yaml")
        with open(config) as stream:
            params = yaml.safe_load(stream)
        params.update(mode="localize", x=x, y=y, theta=yaw)
        rospy.set_param("/localizer_known", params)
        self.spawn(executable("map_publisher"), f"_map_file:={yaml_file}",
                   "__name:=known_map_publisher")
        watch = LocalizationWatch("/localizer_known")
        self.spawn(executable("localizer"), "__name:=localizer_known")
        self.assertTrue(watch.wait_for_state("tracking", TIMEOUT),
                        f"not localised on the saved map: state {watch.state_name()}")
        self.assertTrue(wait_until(lambda: same_map(explored, self.built.latest()), TIMEOUT),
                        "/map is not the saved map")
        goal = rospy.get_param("~known_map_goal")
        result = self.mission.go_to(*goal)
        rospy.loginfo(f"on the saved map: {result.summary()}")
        self.assertTrue(result.reached, result.summary())
        self.assertEqual(self.mission.collisions, 0, "the simulator reported a collision")


if __name__ == "__main__":
    rostest.rosrun("diff_drive_nav", "exploration", Exploration)
