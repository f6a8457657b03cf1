#!/usr/bin/env python3
"""rostest of prm_planner's live tuning (test/planner_reconfigure.test):

- the server starts from the node's safety_margin (config/prm_planner.yaml);
- a negative margin is refused: the reply keeps the old value, the log names the rule, and no
  new inflated map comes;
- a larger margin is taken: the map is re-inflated at once (~inflated_map, with the roadmap
  rebuilt) and blocks more cells.
Every wait is bounded.
"""
import threading
import unittest

import dynamic_reconfigure.client
import rospy
import rostest
from nav_msgs.msg import OccupancyGrid
from rosgraph_msgs.msg import Log

WAIT = 60.0  # [s]


def blocked(grid):
    return sum(1 for cell in grid.data if cell != 0)


class PlannerReconfigure(unittest.TestCase):
    def test_safety_margin(self):
        rospy.init_node("test_planner_reconfigure")
        lock = threading.Condition()
        maps, errors = [], []

        def on_map(msg):
            with lock:
                maps.append(msg)
                lock.notify_all()

        def wait_maps(count):
            deadline = rospy.get_time() + WAIT
            with lock:
                while len(maps) < count and rospy.get_time() < deadline:
                    lock.wait(0.1)
                return len(maps) >= count

        rospy.Subscriber("prm_planner/inflated_map", OccupancyGrid, on_map)
        rospy.Subscriber("/rosout", Log, lambda m: m.level >= Log.ERROR and errors.append(m.msg))
        self.assertTrue(wait_maps(1), "no inflated map")
        client = dynamic_reconfigure.client.Client("/prm_planner", timeout=30.0)
        self.assertAlmostEqual(client.get_configuration(timeout=10.0)["safety_margin"], 0.03)
        before = blocked(maps[0])

        reply = client.update_configuration({"safety_margin": -0.1})
        self.assertAlmostEqual(reply["safety_margin"], 0.03, msg="a negative margin was taken")
        deadline = rospy.get_time() + 5.0
        while not any("reconfigure refused" in e and "safety_margin" in e for e in errors):
            self.assertLess(rospy.get_time(), deadline, f"no refusal in the log: {errors}")
            rospy.sleep(0.1)
        self.assertEqual(len(maps), 1, "a refused margin re-inflated the map")

        reply = client.update_configuration({"safety_margin": 0.15})
        self.assertAlmostEqual(reply["safety_margin"], 0.15)
        self.assertTrue(wait_maps(2), "no new inflated map after the new margin")
        after = blocked(maps[1])
        self.assertGreater(after, before, f"{after} blocked cells with 0.15 m, {before} with 0.03 m")


if __name__ == "__main__":
    rostest.rosrun("diff_drive_nav", "planner_reconfigure", PlannerReconfigure)
