#!/usr/bin/env python3
"""Rostest of the localizer's input checks, the node alone on real topics.

An empty map and a map without walls are refused with a warning naming the fault; a scan in a
frame with no transform to base_link and a scan without odometry (no odom -> base_link) are
dropped with a warning naming it, and nothing is published for them; a scan with NaN / inf
ranges is used without them (their count on ~state) and localises in a square room from
a start 0.1 m off; /diagnostics says so; an /initialpose in the map frame restarts the search
(one in another frame is refused); scans of too few returns to match coast on the odometry
(~state says so) and do not make the localizer lost. Every wait is bounded.
"""
import contextlib
import math
import threading
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from geometry_msgs.msg import PoseWithCovarianceStamped, TransformStamped
from nav_msgs.msg import OccupancyGrid
from rosgraph_msgs.msg import Log
from sensor_msgs.msg import LaserScan
from tf2_msgs.msg import TFMessage

from diff_drive_nav import rostest_fixture
from diff_drive_nav.msg import LocalizationState

TIMEOUT = 10.0  # [s]
RESOLUTION = 0.05
SIZE = 100  # cells: a 5 m square room, walls 0.1 m thick
INNER = (0.1, 4.9)  # wall faces [m]
ROBOT = (2.5, 2.3)  # true robot position, heading 0 [m]
LASER_X = 0.1  # laser_link in base_link [m]
BEAMS = 360


def wait_until(condition, timeout=TIMEOUT):
    return rostest_fixture.wait_until(condition, timeout, period=0.02)


def repeating(condition, repeat, period):
    """condition, which first calls repeat() (when given) if period [s] has passed since it last
    did: for a wait that sends something again until its answer comes."""
    last = [None]

    def check():
        now = rospy.get_rostime()
        if repeat is not None and (last[0] is None or (now - last[0]).to_sec() > period):
            repeat()
            last[0] = now
        return condition()
    return check


def room(walls=True):
    grid = OccupancyGrid()
    grid.header.frame_id = "map"
    grid.info.resolution = RESOLUTION
    grid.info.width = grid.info.height = SIZE
    grid.info.origin.orientation.w = 1.0
    data = [0] * (SIZE * SIZE)
    if walls:
        for row in range(SIZE):
            for col in range(SIZE):
                if min(row, col) < 2 or max(row, col) >= SIZE - 2:
                    data[row * SIZE + col] = 100
    grid.data = data
    return grid


def transform(parent, child, x, stamp):
    t = TransformStamped()
    t.header.frame_id = parent
    t.header.stamp = stamp
    t.child_frame_id = child
    t.transform.translation.x = x
    t.transform.rotation.w = 1.0
    return t


def room_ranges():
    """Exact ranges from the laser to the room's wall faces."""
    ox, oy = ROBOT[0] + LASER_X, ROBOT[1]
    ranges = []
    for i in range(BEAMS):
        a = -math.pi + i * 2 * math.pi / BEAMS
        c, s = math.cos(a), math.sin(a)
        hits = []
        if c > 1e-9:
            hits.append((INNER[1] - ox) / c)
        if c < -1e-9:
            hits.append((INNER[0] - ox) / c)
        if s > 1e-9:
            hits.append((INNER[1] - oy) / s)
        if s < -1e-9:
            hits.append((INNER[0] - oy) / s)
        ranges.append(min(hits))
    return ranges


class LocalizerInputs(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("localizer_inputs_test")
        cls.lock = threading.Lock()
        cls.diagnostics = []
        cls.pose = None
        rospy.Subscriber("/localizer/pose", PoseWithCovarianceStamped,
                         lambda msg: setattr(cls, "pose", msg.pose.pose))
        cls.logs = rostest_fixture.TopicRecorder("/rosout", Log, cls.lock)
        rospy.Subscriber("/diagnostics", DiagnosticArray, cls.on_diagnostics)
        cls.states = rostest_fixture.TopicRecorder("/localizer/state", LocalizationState,
                                                   cls.lock)
        cls.map_pub = rospy.Publisher("/map", OccupancyGrid, queue_size=1, latch=True)
        cls.scan_pub = rospy.Publisher("/scan", LaserScan, queue_size=5)
        cls.tf_pub = rospy.Publisher("/tf", TFMessage, queue_size=10)
        cls.initial_pose_pub = rospy.Publisher("/initialpose", PoseWithCovarianceStamped,
                                               queue_size=1)
        cls.tf_static_pub = rospy.Publisher("/tf_static", TFMessage, queue_size=1, latch=True)
        cls.tf_static_pub.publish(
            TFMessage([transform("base_link", "laser_link", LASER_X, rospy.Time(0))]))
        assert wait_until(lambda: cls.map_pub.get_num_connections() > 0 and
                          cls.scan_pub.get_num_connections() > 0, 30.0), "no localizer"

    @classmethod
    def on_diagnostics(cls, msg):
        with cls.lock:
            cls.diagnostics += [s for s in msg.status if "localization" in s.name]

    def diagnosed(self, level, text, repeat=None):
        """A /diagnostics status of the localizer at level, its message holding text, arrives
        after this call (bounded wait); repeat() is called every 0.1 s meanwhile."""
        with self.lock:
            seen = len(self.diagnostics)

        def found():
            with self.lock:
                return any(s.level == level and text in s.message for s in self.diagnostics[seen:])
        return wait_until(repeating(found, repeat, 0.1))

    def warned(self, *words, repeat=None):
        """A warning of the localizer holding every word arrives (bounded wait); repeat() is
        called every 0.2 s meanwhile (e.g. a scan again, until tf has the laser's mount)."""
        def found():
            with self.lock:
                return any(m.name == "/localizer" and m.level >= Log.WARN
                           and all(w in m.msg for w in words) for m in self.logs.messages)
        return wait_until(repeating(found, repeat, 0.2))

    @contextlib.contextmanager
    def odometry(self):
        """odom -> base_link (the robot still) on /tf every 0.02 s, while in the block."""
        stop = threading.Event()

        def publish():
            while not stop.is_set() and not rospy.is_shutdown():
                self.tf_pub.publish(TFMessage([transform("odom", "base_link", 0.0,
                                                         rospy.Time.now())]))
                rospy.sleep(0.02)
        thread = threading.Thread(target=publish)
        thread.start()
        try:
            yield
        finally:
            stop.set()
            thread.join()

    def scan(self, frame, ranges, stamp):
        msg = LaserScan()
        msg.header.frame_id = frame
        msg.header.stamp = stamp
        msg.angle_min = -math.pi
        msg.angle_increment = 2 * math.pi / BEAMS
        msg.angle_max = msg.angle_min + (BEAMS - 1) * msg.angle_increment
        msg.range_min = 0.05
        msg.range_max = 6.0
        msg.ranges = ranges
        return msg

    def publish_scan(self, ranges):
        """A scan of laser_link stamped 0.05 s ago (within the odometry already on /tf)."""
        self.scan_pub.publish(self.scan("laser_link", ranges,
                                        rospy.Time.now() - rospy.Duration(0.05)))

    def test_1_empty_map_and_map_without_walls_are_refused(self):
        self.assertTrue(self.diagnosed(DiagnosticStatus.ERROR, "no scan processed yet"))
        # Each map is sent again until its warning arrives: /rosout drops what the localizer
        # logs before its connection to this test stands (a loaded machine makes that late).
        empty = OccupancyGrid()
        empty.header.frame_id = "map"  # all zero: no cells, no resolution either
        self.assertTrue(self.warned("map on", "ignored", "empty",
                                    repeat=lambda: self.map_pub.publish(empty)))
        unscaled = room()
        unscaled.info.resolution = 0.0  # cells, but no size for them
        self.assertTrue(self.warned("map on", "ignored", "resolution",
                                    repeat=lambda: self.map_pub.publish(unscaled)))
        no_walls = room(walls=False)
        self.assertTrue(self.warned("map on", "ignored", "no wall",
                                    repeat=lambda: self.map_pub.publish(no_walls)))

    def assert_scan_dropped(self, frame, *words):
        """Scans of frame stamped now, sent again (the first ones may come before tf has the
        laser's static mount) until the localizer warns with every word, make no state."""
        with self.lock:
            before = len(self.states.messages)
        self.assertTrue(self.warned(*words, repeat=lambda: self.scan_pub.publish(
            self.scan(frame, room_ranges(), rospy.Time.now()))))
        with self.lock:
            self.assertEqual(len(self.states.messages), before, "a state for a dropped scan")

    def test_2_scan_in_an_unknown_frame_is_dropped(self):
        self.map_pub.publish(room())
        self.assert_scan_dropped("mystery_frame", "mystery_frame", "no transform to base_link")

    def test_3_scan_without_odometry_is_dropped(self):
        self.assert_scan_dropped("laser_link", "no odometry", "odom -> base_link")

    def test_4_nan_and_inf_ranges_are_dropped_and_the_rest_localises(self):
        ranges = room_ranges()
        for i in range(0, BEAMS, 4):
            ranges[i] = float("nan")
        for i in range(1, BEAMS, 37):
            ranges[i] = float("-inf")
        for i in range(2, BEAMS, 41):
            ranges[i] = float("inf")  # no return: not a fault
        bad = sum(1 for r in ranges if math.isnan(r) or r == float("-inf"))
        with self.odometry():
            def tracking():
                rospy.sleep(0.05)
                self.publish_scan(ranges)
                with self.lock:
                    return bool(self.states.messages) and self.states.latest.state == "tracking"
            self.assertTrue(wait_until(tracking), "not tracking")
            self.assertTrue(
                self.diagnosed(DiagnosticStatus.OK, "tracking",
                               repeat=lambda: self.publish_scan(ranges)),
                "no OK on /diagnostics while tracking")
        with self.lock:
            state = self.states.latest
        self.assertEqual(state.invalid_ranges, bad)
        self.assertTrue(state.good)
        self.assertGreater(state.quality, 0.95)
        self.assertTrue(self.warned(f"{bad} of {BEAMS} ranges dropped"))

    def test_5_initial_pose_restarts_the_search_and_one_in_another_frame_is_refused(self):
        def initial_pose(frame, x, y, yaw):
            msg = PoseWithCovarianceStamped()
            msg.header.frame_id = frame
            msg.header.stamp = rospy.Time.now()
            msg.pose.pose.position.x = x
            msg.pose.pose.position.y = y
            msg.pose.pose.orientation.z = math.sin(yaw / 2)
            msg.pose.pose.orientation.w = math.cos(yaw / 2)
            return msg
        with self.odometry():
            self.assertTrue(wait_until(lambda: self.initial_pose_pub.get_num_connections() > 0))
            self.initial_pose_pub.publish(initial_pose("odom", 1.0, 1.0, 0.0))
            self.assertTrue(self.warned("initial pose ignored", "'odom'"))
            with self.lock:
                seen = len(self.states.messages)
            # 0.25 m and 0.15 rad off the truth: the next scan searches and finds it.
            self.initial_pose_pub.publish(initial_pose("map", ROBOT[0] + 0.2, ROBOT[1] - 0.15,
                                                       0.15))

            def searched_and_tracking():
                self.publish_scan(room_ranges())
                rospy.sleep(0.05)
                with self.lock:
                    fresh = self.states.messages[seen:]
                    return (any(s.searched for s in fresh) and fresh[-1].state == "tracking"
                            and not fresh[-1].searched)
            self.assertTrue(wait_until(searched_and_tracking), "no search after /initialpose")
            self.assertTrue(wait_until(lambda: self.pose is not None and math.hypot(
                self.pose.position.x - ROBOT[0], self.pose.position.y - ROBOT[1]) < 0.01))
            self.assertLess(abs(2 * math.atan2(self.pose.orientation.z, self.pose.orientation.w)),
                            math.radians(0.5))

    def test_6_scans_too_sparse_to_match_coast_and_do_not_lose_the_pose(self):
        # 8 returns, the other beams +inf (nothing within range: an open hall), twice as many
        # scans as lost_after (5) bad matches would take to be lost.
        sparse = [r if i % 45 == 0 else float("inf") for i, r in enumerate(room_ranges())]
        with self.odometry():
            def tracking():
                self.publish_scan(room_ranges())
                rospy.sleep(0.05)
                with self.lock:
                    return bool(self.states.messages) and self.states.latest.good
            self.assertTrue(wait_until(tracking), "not tracking on full scans")
            with self.lock:
                seen = len(self.states.messages)

            def coasted(count):
                def check():
                    self.publish_scan(sparse)
                    rospy.sleep(0.05)
                    with self.lock:
                        return len(self.states.messages) - seen >= count
                return check
            self.assertTrue(wait_until(coasted(10)), "no states for the sparse scans")
            with self.lock:
                fresh = self.states.messages[seen:]
            for state in fresh:
                self.assertTrue(state.coasting, state.problem)
                self.assertFalse(state.good)
                self.assertEqual(state.state, "tracking")
                self.assertEqual(state.points, 8)
                self.assertIn("coasting on the odometry", state.problem)
            self.assertTrue(self.warned("too few returns to match", "not a bad match"))
            self.assertTrue(self.diagnosed(DiagnosticStatus.WARN,
                                           "tracking, only 8 returns (need 10): coasting",
                                           repeat=lambda: self.publish_scan(sparse)))
            # Full scans match again.
            self.assertTrue(wait_until(tracking), "no good match after the sparse scans")


if __name__ == "__main__":
    rostest.rosrun("diff_drive_nav", "localizer_inputs", LocalizerInputs)
