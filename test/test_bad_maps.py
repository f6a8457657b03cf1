#!/usr/bin/env python3
"""rostest: /map messages that are hostile or broken must be refused
by every node that reads /map, each with a logged reason, and each node must keep running on the
last valid map: the planner still plans on it, the simulator's walls still stop the robot.
Every wait is bounded.
"""
import threading
import time
import unittest

import rosnode
import rospy
import rostest
from geometry_msgs.msg import PoseStamped, Twist
from nav_msgs.msg import OccupancyGrid
from nav_msgs.srv import GetPlan
from rosgraph_msgs.msg import Log
from std_msgs.msg import Bool

from diff_drive_nav.rostest_fixture import TopicRecorder, wait_until

WAIT = 30.0          # bound of every wait [s of wall time]
WALL_X = 3.0         # the good map's wall: every cell with x >= WALL_X is occupied [m]
RESOLUTION = 0.05    # [m/cell]
SIZE = 120           # cells per side of the good map (6 m x 6 m from the origin)
READERS = ["/simulator", "/prm_planner", "/controller"]  # the nodes that subscribe to /map


def good_map():
    grid = OccupancyGrid()
    grid.header.frame_id = "map"
    grid.info.resolution = RESOLUTION
    grid.info.width = grid.info.height = SIZE
    grid.info.origin.orientation.w = 1.0
    wall_col = int(round(WALL_X / RESOLUTION))
    row = [0] * wall_col + [100] * (SIZE - wall_col)
    grid.data = row * SIZE
    return grid


def bad_maps():
    """(name, message, words the refusal must contain) of each fault listed here."""
    maps = []
    huge = good_map()
    huge.info.width = huge.info.height = 2147483647  # D1: 4.6e18 cells claimed, no data
    huge.data = []
    maps.append(("2147483647 x 2147483647, no data", huge, "limit"))
    empty = good_map()
    empty.info.width = 0  # D4: an empty world
    empty.data = []
    maps.append(("width 0", empty, "empty"))
    nan_origin = good_map()
    nan_origin.info.origin.position.x = float("nan")  # D4
    maps.append(("NaN origin", nan_origin, "origin"))
    zero_resolution = good_map()
    zero_resolution.info.resolution = 0.0  # D5
    maps.append(("resolution 0", zero_resolution, "resolution"))
    fine = good_map()
    fine.info.resolution = 1e-6  # D6
    maps.append(("resolution 1e-6", fine, "resolution"))
    short = good_map()
    short.data = short.data[:-1]  # data length != width x height
    maps.append(("one value short", short, "cell values"))
    return maps


class BadMaps(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_bad_maps")
        cls.lock = threading.Lock()
        cls.logs = TopicRecorder("/rosout", Log, cls.lock)
        cls.collision = False
        rospy.Subscriber("simulator/collision", Bool, cls.on_collision)
        # A queue for every map of the test: a map still queued for a slow reader is not dropped
        # for the next one (each reader gets the good map, then each bad one, in order).
        cls.map_pub = rospy.Publisher("map", OccupancyGrid, queue_size=len(bad_maps()) + 1,
                                      latch=True)
        cls.cmd_pub = rospy.Publisher("cmd_vel", Twist, queue_size=1)
        rospy.wait_for_service("prm_planner/make_plan", WAIT)
        cls.make_plan = rospy.ServiceProxy("prm_planner/make_plan", GetPlan)

    @classmethod
    def on_collision(cls, msg):
        with cls.lock:
            cls.collision = cls.collision or msg.data

    def wait_for(self, condition, timeout=WAIT):
        return wait_until(condition, timeout, self.lock, period=0.02, wall_clock=True)

    def plan_to(self, x, y):
        start, goal = PoseStamped(), PoseStamped()
        start.header.frame_id = goal.header.frame_id = "map"
        start.pose.position.x, start.pose.position.y = 1.0, 1.0
        goal.pose.position.x, goal.pose.position.y = x, y
        start.pose.orientation.w = goal.pose.orientation.w = 1.0
        return self.make_plan(start, goal, 0.0).plan.poses

    def refusal_from(self, node, words, since):
        for msg in self.logs.messages[since:]:
            if msg.name == node and msg.level >= Log.ERROR and "refused" in msg.msg \
                    and words in msg.msg:
                return msg.msg
        return None

    def test_bad_maps_are_refused_and_the_last_good_map_kept(self):
        # Every reader connected first: one that connects later would get only the latched bad
        # map of the moment and never have had the good one to keep.
        self.assertTrue(
            self.wait_for(lambda: self.map_pub.get_num_connections() >= len(READERS)),
            "not all of %s subscribe to /map within %.0f s (%d connected)"
            % (READERS, WAIT, self.map_pub.get_num_connections()))
        self.map_pub.publish(good_map())
        deadline = time.monotonic() + WAIT
        while not self.plan_to(2.0, 2.0):
            self.assertLess(time.monotonic(), deadline, "no plan on the good map")
            time.sleep(0.2)
        self.assertFalse(self.plan_to(4.0, 2.0), "a goal inside the wall was planned")

        for name, msg, words in bad_maps():
            with self.lock:
                since = len(self.logs.messages)
            self.map_pub.publish(msg)
            for node in READERS:
                self.assertTrue(
                    self.wait_for(lambda: self.refusal_from(node, words, since) is not None),
                    "%s: no refusal naming '%s' from %s" % (name, words, node))
            with self.lock:
                rospy.loginfo("%s: %s", name, self.refusal_from("/prm_planner", words, since))
            for node in READERS:
                self.assertTrue(rosnode.rosnode_ping(node, max_count=1),
                                "%s died on the map with %s" % (node, name))
            # D5: the planner still plans on the good map (not "no map received yet").
            self.assertTrue(self.plan_to(2.0, 2.0), "%s: the planner lost its map" % name)

        # D4: the simulator's world is still the good map: driving at the wall collides.
        twist = Twist()
        twist.linear.x = 0.3
        deadline = time.monotonic() + WAIT
        while not self.collision and time.monotonic() < deadline and not rospy.is_shutdown():
            self.cmd_pub.publish(twist)
            time.sleep(0.05)
        self.cmd_pub.publish(Twist())
        self.assertTrue(self.collision, "the robot drove through the wall: the world was lost")


if __name__ == "__main__":
    rostest.rosrun("diff_drive_nav", "bad_maps", BadMaps)
