#!/usr/bin/env python3
"""Rostest of sim.launch localization:=mapping, through the real topics.

The localizer builds /map from nothing while the robot drives to goals on that growing map; its
pose must stay within the required bounds of the truth, and the map must agree with the true
world (on /sim_world, the simulator's) on >= 97 % of the cells it knows. The map is then saved
through ~save_map and through the save_map CLI, and map_publisher must load each file back
cell for cell. Every wait is bounded.
"""
import math
import os
import shutil
import subprocess
import tempfile
import unittest

import rospy
import rostest
from roslib.packages import find_node
from nav_msgs.msg import OccupancyGrid

from diff_drive_nav.localization_watch import LocalizationWatch, compare_maps
from diff_drive_nav.rostest_fixture import (TopicRecorder, assert_localised_within,
                                            drive_to_goals, localisation_mission, wait_until)
from diff_drive_nav.srv import SaveMap

# Required: localisation error worst < 5 cm, heading < 1 deg; built map agreement >= 97 %.
WORST_POSITION = 0.05
WORST_HEADING = math.radians(1.0)
MIN_AGREEMENT = 0.97
OCCUPIED = 65
TIMEOUT = 30.0  # [s]


def executable(name):
    """The package's executable (not through rosrun, whose search walks the whole package)."""
    found = find_node("diff_drive_nav", name)
    assert found, f"no executable {name} in diff_drive_nav"
    return found[0]


class MappingMode(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("localization_mapping_test")
        cls.mission = localisation_mission(WORST_POSITION, WORST_HEADING)
        cls.watch = LocalizationWatch()
        cls.built = TopicRecorder("/map", OccupancyGrid, keep_all=False)
        cls.truth = TopicRecorder("/sim_world", OccupancyGrid, keep_all=False)
        cls.folder = tempfile.mkdtemp(prefix="localization_mapping_")
        assert cls.mission.wait_until_ready(), "no ground truth or planner map within 60 s"

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.folder, ignore_errors=True)

    def test_1_builds_the_map_while_driving_on_it(self):
        self.assertTrue(self.watch.wait_for_state("tracking", TIMEOUT),
                        f"not tracking: state {self.watch.state_name()}")
        self.watch.start()
        drive_to_goals(self, self.mission, rospy.get_param("~goals"))
        assert_localised_within(self, self.watch.localizer, WORST_POSITION, WORST_HEADING)
        self.assertTrue(wait_until(lambda: self.truth.latest is not None, TIMEOUT),
                        "no true map on /sim_world")
        built = self.built.latest
        known, _, share = compare_maps(built, self.truth.latest, OCCUPIED)
        rospy.loginfo(f"built map {built.info.width} x {built.info.height}: {known} cells known, "
                      f"{100 * share:.2f} % agree with the true map")
        self.assertGreater(known, 2000)
        self.assertGreaterEqual(share, MIN_AGREEMENT)

    def reload(self, yaml, topic):
        """map_publisher on the saved file, publishing on topic; its first message."""
        inbox = TopicRecorder(topic, OccupancyGrid, keep_all=False)
        process = subprocess.Popen(
            [executable("map_publisher"), f"_map_file:={yaml}",
             f"map:={topic}", f"map_metadata:={topic}_metadata", f"static_map:={topic}_static",
             f"__name:=reload_{topic.strip('/')}"])
        try:
            self.assertTrue(wait_until(lambda: inbox.latest is not None, TIMEOUT),
                            f"map_publisher published nothing of {yaml}")
        finally:
            process.terminate()
            process.wait(10)
        return inbox.latest

    def same_map(self, expected, actual):
        """Equal size, resolution, origin and cells."""
        e, a = expected.info, actual.info
        return ((a.width, a.height) == (e.width, e.height)
                and abs(a.resolution - e.resolution) < 1e-7
                and abs(a.origin.position.x - e.origin.position.x) < 1e-6
                and abs(a.origin.position.y - e.origin.position.y) < 1e-6
                and list(actual.data) == list(expected.data))

    def assert_published_map_is(self, reloaded, what):
        """/map (its latest message, waited for) is the reloaded file, cell for cell."""
        self.assertTrue(wait_until(lambda: self.built.latest is not None and self.same_map(
            self.built.latest, reloaded), TIMEOUT),
            f"{what}: the file loads back as {reloaded.info.width} x {reloaded.info.height}, "
            f"/map is {self.built.latest.info.width} x {self.built.latest.info.height}"
            " or differs in its cells")

    def test_2_saved_map_loads_back_unchanged(self):
        rospy.wait_for_service("/localizer/save_map", TIMEOUT)
        base = os.path.join(self.folder, "service")
        response = rospy.ServiceProxy("/localizer/save_map", SaveMap)(base)
        self.assertTrue(response.success, response.message)
        self.assertEqual(response.yaml_file, base + ".yaml")
        # The service publishes the map it saved on /map.
        reloaded = self.reload(response.yaml_file, "/reloaded_service")
        self.assertGreater(sum(1 for v in reloaded.data if v == 100), 100)
        self.assertGreater(sum(1 for v in reloaded.data if v == 0), 1000)
        self.assert_published_map_is(reloaded, "~save_map")

        # The CLI writes what it receives on /map (the latched last one).
        cli_base = os.path.join(self.folder, "cli")
        output = subprocess.run([executable("save_map"), "-f", cli_base],
                                capture_output=True, text=True, timeout=60)
        self.assertEqual(output.returncode, 0, output.stderr)
        self.assert_published_map_is(self.reload(cli_base + ".yaml", "/reloaded_cli"), "save_map")

        failed = rospy.ServiceProxy("/localizer/save_map", SaveMap)("/nonexistent-folder/map")
        self.assertFalse(failed.success)
        self.assertIn("nonexistent-folder", failed.message)


if __name__ == "__main__":
    rostest.rosrun("diff_drive_nav", "localization_mapping", MappingMode)
