"""What the Python rostests (test/*.py) and the benchmarks share: bounded waits, topic
recorders, a cmd_vel stream, move_base goals and obstacle markers for the simulator.

Every wait is bounded: it polls its condition until it holds or the timeout passes, never a
fixed sleep that hopes. The timeout is in ROS time (the simulator's /clock under use_sim_time,
so a loaded machine does not make a slow simulation time out), or in wall time where the
condition does not depend on the simulation (wall_clock=True).
"""
import threading
import time
import xmlrpc.client

import rosgraph
import rosnode
import rospy
from geometry_msgs.msg import Twist
from move_base_msgs.msg import MoveBaseGoal
from nav_msgs.msg import OccupancyGrid, Path
from visualization_msgs.msg import Marker, MarkerArray

from diff_drive_nav.mission import Mission

# How often a wait looks at its condition [s]: a polling period, not a wait itself.
POLL_PERIOD = 0.05


def wait_until(condition, timeout, lock=None, period=POLL_PERIOD, wall_clock=False):
    """Polls condition() (with lock held, when given: the lock the callbacks take) until it
    holds or timeout [s] passes; looks once more at the end. Whether it held."""
    now = time.monotonic if wall_clock else rospy.get_time
    sleep = time.sleep if wall_clock else rospy.sleep

    def holds():
        if lock is None:
            return condition()
        with lock:
            return condition()

    deadline = now() + timeout
    while not rospy.is_shutdown() and now() < deadline:
        if holds():
            return True
        sleep(period)
    return holds()


class TopicRecorder:
    """Records the messages of a topic: every one (keep_all) or the latest, and how many came.

    The callbacks run on rospy's threads: read `messages`, `latest` and `count` with `lock`
    held (wait_until(..., lock=recorder.lock) does). Several recorders may share one lock.
    """

    def __init__(self, topic, message_type, lock=None, keep_all=True):
        self.lock = lock if lock is not None else threading.Lock()
        self.keep_all = keep_all
        self.messages = []
        self.latest = None
        self.count = 0
        self.subscriber = rospy.Subscriber(topic, message_type, self._on_message)

    def _on_message(self, msg):
        with self.lock:
            if self.keep_all:
                self.messages.append(msg)
            self.latest = msg
            self.count += 1

    def clear(self):
        """Forgets the messages recorded so far (the count goes on)."""
        with self.lock:
            self.messages.clear()


class TwistStream:
    """Streams cmd_vel from a thread of its own at rate [Hz], as a teleop or a controller would,
    so that a test only sets what is commanded: command(v, omega) or silence (None)."""

    def __init__(self, topic="cmd_vel", rate=20.0, v=None, omega=0.0):
        self._lock = threading.Lock()
        self._twist = None
        self._running = True
        self._rate = rate
        self.publisher = rospy.Publisher(topic, Twist, queue_size=10)
        self.command(v, omega)
        threading.Thread(target=self._stream, daemon=True).start()

    def command(self, v, omega=0.0):
        """Sends v [m/s] and omega [rad/s] from now on; v None: nothing at all."""
        twist = None
        if v is not None:
            twist = Twist()
            twist.linear.x, twist.angular.z = v, omega
        with self._lock:
            self._twist = twist

    def stop(self):
        """Ends the stream for good."""
        self._running = False

    def _stream(self):
        rate = rospy.Rate(self._rate)
        while self._running and not rospy.is_shutdown():
            with self._lock:
                twist = self._twist
            if twist is not None:
                self.publisher.publish(twist)
            rate.sleep()


def node_pid(name):
    """(URI, pid) of a registered node, (None, None) when the master does not know it."""
    try:
        uri = rosnode.get_api_uri(rosgraph.Master(rospy.get_name()), name, skip_cache=True)
    except rosnode.ROSNodeIOException:
        return None, None
    if not uri:
        return None, None
    try:
        code, _, pid = xmlrpc.client.ServerProxy(uri).getPid(rospy.get_name())
    except (OSError, xmlrpc.client.Error):
        return uri, None  # registered, but its process is gone
    return (uri, pid) if code == 1 else (uri, None)


def move_base_goal(x, y, frame_id="map"):
    """A move_base goal at (x, y) [m] facing +x in frame_id."""
    goal = MoveBaseGoal()
    goal.target_pose.header.frame_id = frame_id
    goal.target_pose.pose.position.x, goal.target_pose.pose.position.y = x, y
    goal.target_pose.pose.orientation.w = 1.0
    return goal


def box_marker(name, x, y, size_x, size_y, size_z, frame_id="map", action=Marker.ADD):
    """An unplanned box obstacle for ~obstacle_updates of the simulator: centre (x, y) [m],
    sides [m], axis-aligned; action Marker.DELETE takes the box of that name away."""
    box = Marker(ns=name, type=Marker.CUBE, action=action)
    box.header.frame_id = frame_id
    box.pose.position.x, box.pose.position.y = x, y
    box.pose.orientation.w = 1.0
    box.scale.x, box.scale.y, box.scale.z = size_x, size_y, size_z
    return box


def controller_mission(extra_position=0.0, extra_heading=0.0):
    """A Mission on the launch's speed limit and the controller's goal tolerances, widened by
    extra_position [m] and extra_heading [rad] (0: a robot that drives on the true pose)."""
    return Mission(
        max_linear_speed=rospy.get_param("max_linear_speed", 0.5),
        xy_tolerance=rospy.get_param("/controller/xy_tolerance", 0.02) + extra_position,
        yaw_tolerance=rospy.get_param("/controller/yaw_tolerance", 0.03) + extra_heading)


def localisation_mission(worst_position, worst_heading):
    """A Mission for a robot that drives on the localizer's pose: the controller stops when ITS
    pose is within its tolerance, so the true pose is within that plus the localisation error
    (worst_position [m], worst_heading [rad])."""
    return controller_mission(worst_position, worst_heading)


def drive_to_goals(test, mission, goals, at_rest=False):
    """Drives to each goal (x [m], y [m], yaw [rad]) in turn; asserts (on the unittest.TestCase
    test) that each is reached (with at_rest: and the robot at rest there) and that the simulator
    saw no collision."""
    for goal in goals:
        result = mission.go_to(*goal)
        rospy.loginfo(result.summary())
        test.assertTrue(result.reached, result.summary())
        if at_rest:
            test.assertTrue(result.at_rest, result.summary())
        test.assertEqual(mission.collisions, 0, "the simulator reported a collision")


def assert_localised_within(test, errors, worst_position, worst_heading, min_count=50):
    """Asserts that the localizer's errors (LocalizationWatch.localizer) stayed within
    worst_position [m] and worst_heading [rad] over more than min_count poses."""
    rospy.loginfo(errors.summary("localizer"))
    test.assertGreater(errors.count(), min_count)
    test.assertLess(errors.worst(), worst_position, errors.summary("localizer"))
    test.assertLess(errors.worst_heading(), worst_heading, errors.summary("localizer"))


class ObstacleScenario:
    """A base of the unittest.TestCase classes that put unplanned obstacles in sim.launch's way
    and watch what the navigation makes of them: the mission (ground truth, collisions), /map,
    every /plan and /obstacle_map (recorders sharing `lock`) and the simulator's
    ~obstacle_updates."""

    @classmethod
    def set_up_scenario(cls, node_name):
        rospy.init_node(node_name)
        cls.mission = Mission(max_linear_speed=rospy.get_param("max_linear_speed", 0.5))
        assert cls.mission.wait_until_ready(), "no ground truth, planner map or move_base server"
        cls.lock = threading.Lock()
        cls.map = rospy.wait_for_message("/map", OccupancyGrid, 30.0)
        cls.plans = TopicRecorder("/plan", Path, cls.lock)
        cls.obstacle_maps = TopicRecorder("/obstacle_map", OccupancyGrid, cls.lock)
        cls.obstacles = rospy.Publisher("/simulator/obstacle_updates", MarkerArray, queue_size=1,
                                        latch=True)
