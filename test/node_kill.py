#!/usr/bin/env python3
"""rostest: each node is killed (SIGKILL) in turn during a mission.

Parameters (from the .test file):
  ~nodes          names of the nodes to kill, in order (each must be respawned by the launch
                  file: respawn="true")
  ~command_path   the subset of ~nodes that carry the velocity command to the wheels: with one
                  of them dead the robot must stop
  ~not_respawned  the subset of ~nodes the launch file does not restart (the localizer): with
                  one of them dead the robot must stop (its pose goes stale) and stay stopped;
                  it is the last node killed
  ~goals          two far-apart goals [[x, y, yaw], [x, y, yaw]]: each kill happens on the
                  way to the one farther from the robot, and afterwards the robot drives to
                  the one farther from where it then is

For each node: a goal is sent (the farther of ~goals) and, once the robot drives at speed, the
node is killed. Where the
node is on the command path, the robot (the simulator's ground truth) must come to rest within
the issue's bound, the motor driver's cmd_timeout + STOP_SLACK (never less than the timeout of
whoever watches that command + STOP_SLACK: the motor driver's cmd_timeout for the controller's
and cmd_mux's cmd_vel, the simulator's wheel_cmd_timeout for the motor driver's wheel_cmd, the
controller's pose_timeout for the localizer's map -> odom), measured on the ground truth's
(simulated) stamps, and stay at rest
until the launch file has respawned the node; after that it may move again only on a
trajectory made after the kill (no stale command is replayed). Every node, once respawned,
must have recovered what it publishes latched (`recovered` below: a new subscriber gets it from
the new process), and once the goal of the kill has ended (reached, or aborted by move_base)
the farther of the two goals must be planned and driven to, reached at rest, without
collision.
Every wait is bounded.
"""
import os
import signal
import threading
import unittest

import rospy
import rostest
from geometry_msgs.msg import Twist
from nav_msgs.msg import OccupancyGrid, Odometry
from tf2_msgs.msg import TFMessage

from diff_drive_nav.mission import REST_ANGULAR_SPEED, REST_LINEAR_SPEED, Mission
from diff_drive_nav.msg import Trajectory
from diff_drive_nav.rostest_fixture import node_pid

# The robot must be at rest within the watching node's timeout + this [s of simulated time]:
# the motors' braking (PI loops to zero set-points, or 0 V and the motor's time constant).
STOP_SLACK = 0.5
# Speed at which the robot counts as under way before the kill [m/s].
UNDER_WAY_SPEED = 0.25
# After the stop the robot counts as moving again above this speed [m/s].
MOVING_AGAIN_SPEED = 0.02
MOVING_TIMEOUT = 40.0  # goal sent -> under way [s simulated]
TF_TIMEOUT = 60.0  # start -> map -> odom published [s wall]
RESPAWN_TIMEOUT = 40.0  # kill -> the master knows a new process under the name [s simulated]
RECOVERY_TIMEOUT = 40.0  # respawn -> the latched topics of the new process [s simulated]
STILL_WINDOW = 3.0  # a node that is not respawned: the robot stays put this long [s simulated]
GOAL_DONE_TIMEOUT = 60.0  # respawn -> the goal of the kill has ended one way or another


class Watch:
    """What the ground truth, /cmd_vel and /trajectory did after one kill (simulated time)."""

    def __init__(self, kill_time):
        self.kill_time = kill_time
        self.stop_time = None  # stamp of the first ground truth at rest after the kill
        self.new_trajectory_time = None  # receipt of the first /trajectory made after the kill
        self.moved_without_new_trajectory = None  # (stamp, speed) of such a motion
        # receipt times of non-zero /cmd_vel after the kill, before a new trajectory
        self.nonzero_cmd_vel = []
        self.respawned_time = None


class NodeKill(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("node_kill_test")
        cls.mission = Mission(max_linear_speed=rospy.get_param("max_linear_speed", 0.5),
                              xy_tolerance=rospy.get_param("/controller/xy_tolerance", 0.02),
                              yaw_tolerance=rospy.get_param("/controller/yaw_tolerance", 0.03))
        assert cls.mission.wait_until_ready(), "no ground truth, planner map or move_base server"
        # A goal sent before map -> odom exists is aborted at once ("no transform"): with the
        # localizer that transform comes only after its first match.
        map_to_odom = threading.Event()

        def on_tf(msg):
            if any(t.header.frame_id.lstrip("/") == "map" and t.child_frame_id.lstrip("/") == "odom"
                   for t in msg.transforms):
                map_to_odom.set()

        tf_subscriber = rospy.Subscriber("/tf", TFMessage, on_tf, queue_size=50)
        assert map_to_odom.wait(TF_TIMEOUT), f"no map -> odom on /tf within {TF_TIMEOUT} s"
        tf_subscriber.unregister()
        cls.lock = threading.Lock()
        cls.watch = None
        rospy.Subscriber("/simulator/ground_truth", Odometry, cls.on_truth, queue_size=50)
        rospy.Subscriber("/cmd_vel", Twist, cls.on_cmd_vel, queue_size=50)
        rospy.Subscriber("/trajectory", Trajectory, cls.on_trajectory, queue_size=10)

    @classmethod
    def on_truth(cls, msg):
        with cls.lock:
            w = cls.watch
            if w is None or msg.header.stamp < w.kill_time:
                return
            v, omega = msg.twist.twist.linear.x, msg.twist.twist.angular.z
            if w.stop_time is None:
                if abs(v) < REST_LINEAR_SPEED and abs(omega) < REST_ANGULAR_SPEED:
                    w.stop_time = msg.header.stamp
            elif (w.new_trajectory_time is None and w.moved_without_new_trajectory is None
                  and abs(v) > MOVING_AGAIN_SPEED):
                w.moved_without_new_trajectory = (msg.header.stamp.to_sec(), v)

    @classmethod
    def on_cmd_vel(cls, msg):
        with cls.lock:
            w = cls.watch
            # Commands of a trajectory made after the kill are no replay.
            if (w is not None and w.new_trajectory_time is None
                    and (msg.linear.x != 0.0 or msg.angular.z != 0.0)):
                w.nonzero_cmd_vel.append(rospy.get_rostime())

    @classmethod
    def on_trajectory(cls, msg):
        with cls.lock:
            w = cls.watch
            if (w is not None and w.new_trajectory_time is None and msg.knot_times
                    and msg.start_time > w.kill_time):
                w.new_trajectory_time = rospy.get_rostime()

    def wait(self, condition, timeout):
        """Waits (bounded, ROS time) until condition() holds."""
        deadline = rospy.get_rostime() + rospy.Duration(timeout)
        while not condition():
            if rospy.is_shutdown() or rospy.get_rostime() >= deadline:
                return False
            rospy.sleep(0.05)
        return True

    def watch_timeout(self, name):
        """Timeout [s] of the node that watches the command `name` produces."""
        if name == "/motor_driver":
            return rospy.get_param("/simulator/wheel_cmd_timeout")
        if name == "/localizer":  # no map -> odom: the controller's pose goes stale
            return rospy.get_param("/controller/pose_timeout")
        return rospy.get_param("/motor_driver/cmd_timeout")

    def stop_bound(self, name):
        """How soon after the kill of `name` the robot must be at rest [s simulated]."""
        return max(self.watch_timeout(name), rospy.get_param("/motor_driver/cmd_timeout")) + \
            STOP_SLACK

    def latched_from_new_process(self, topic, msg_type, new_uri):
        """True when a fresh subscriber gets `topic` (latched) from the process at new_uri."""
        got = threading.Event()

        def on_message(msg):
            header = getattr(msg, "_connection_header", {}) or {}
            caller = header.get("callerid", "")
            uri, _ = node_pid(caller) if caller else (None, None)
            if uri == new_uri:
                got.set()

        subscriber = rospy.Subscriber(topic, msg_type, on_message)
        try:
            return self.wait(got.is_set, RECOVERY_TIMEOUT)
        finally:
            subscriber.unregister()

    def recovered(self, name, new_uri):
        """Checks that the respawned node publishes its latched state again."""
        latched = {
            "/map_publisher": ("/map", OccupancyGrid),
            "/prm_planner": ("/prm_planner/inflated_map", OccupancyGrid),
            "/robot_state_publisher": ("/tf_static", TFMessage),
        }
        if name in latched:
            topic, msg_type = latched[name]
            self.assertTrue(self.latched_from_new_process(topic, msg_type, new_uri),
                            f"the respawned {name} did not publish {topic} (latched) within "
                            f"{RECOVERY_TIMEOUT} s")
        if name == "/move_base":
            # The action client's goal publisher must reach the new server before a goal.
            goal_publisher = self.mission._client.action_client.pub_goal
            self.assertTrue(self.wait(lambda: goal_publisher.get_num_connections() > 0
                                      and self.mission._client.wait_for_server(
                                          rospy.Duration(0.1)), RECOVERY_TIMEOUT),
                            "the respawned move_base server did not connect")

    def farther_goal(self):
        """The one of ~goals farther from the robot."""
        x, y, _ = self.mission.pose()
        return max(rospy.get_param("~goals"), key=lambda g: (g[0] - x) ** 2 + (g[1] - y) ** 2)

    def kill_during_mission(self, name):
        goal = self.farther_goal()
        self.mission.send_goal(*goal)
        self.assertTrue(self.mission.wait_until_moving(UNDER_WAY_SPEED, MOVING_TIMEOUT),
                        f"the robot did not get under way to {goal} before killing {name}")
        old_uri, pid = node_pid(name)
        self.assertIsNotNone(pid, f"no pid for {name}")
        with self.lock:
            NodeKill.watch = Watch(rospy.get_rostime())
        os.kill(pid, signal.SIGKILL)
        rospy.loginfo(f"node_kill: killed {name} (pid {pid}) at {self.watch.kill_time.to_sec():.3f}")
        not_respawned = name in rospy.get_param("~not_respawned", [])
        on_command_path = name in rospy.get_param("~command_path") or not_respawned

        def respawned():
            uri, new_pid = node_pid(name)
            return uri is not None and new_pid is not None and new_pid != pid

        if on_command_path:
            bound = self.stop_bound(name)
            self.assertTrue(self.wait(lambda: self.watch.stop_time is not None, bound + 10.0),
                            f"the robot did not stop after {name} was killed")
            stopped_after = (self.watch.stop_time - self.watch.kill_time).to_sec()
            rospy.loginfo(f"node_kill: {name} killed: robot at rest {stopped_after:.3f} s later")
            self.assertLessEqual(stopped_after, bound, f"{name} killed: the robot stopped only "
                                 f"{stopped_after:.3f} s later (> {bound:.2f} s)")
        if not_respawned:
            # Nothing brings the pose back: the robot must stay where it stopped.
            self.assertTrue(self.mission.stays_still(STILL_WINDOW, 0.005),
                            f"the robot moved after {name} was killed")
            self.assertIsNone(self.watch.moved_without_new_trajectory)
            self.assertEqual(self.mission.collisions, 0, "the simulator reported a collision")
            return
        self.assertTrue(self.wait(respawned, RESPAWN_TIMEOUT), f"{name} was not respawned")
        new_uri, new_pid = node_pid(name)
        with self.lock:
            self.watch.respawned_time = rospy.get_rostime()
        rospy.loginfo(f"node_kill: {name} respawned (pid {new_pid})")
        if on_command_path:
            with self.lock:
                moved = self.watch.moved_without_new_trajectory
                if name != "/motor_driver":
                    late = [t for t in self.watch.nonzero_cmd_vel
                            if (t - self.watch.kill_time).to_sec() > self.watch_timeout(name)]
                else:
                    late = []
            # Nothing replays a command: no motion after the stop until a new trajectory, no
            # non-zero /cmd_vel once the dead node's command has timed out.
            self.assertIsNone(moved, f"{name} killed: the robot moved again (t, v) = {moved} "
                              "without a trajectory made after the kill")
            self.assertEqual(late, [], f"{name} killed: non-zero /cmd_vel after its timeout")
        self.recovered(name, new_uri)
        # The goal of the kill ends (reached, or aborted by move_base), then a new goal: a new
        # plan, trajectory and drive through every respawned node.
        self.wait(self.mission._goal_done, GOAL_DONE_TIMEOUT)
        with self.lock:
            NodeKill.watch = None
        # The farther of the two: a real trip however far the robot got before the kill.
        result = self.mission.go_to(*self.farther_goal())
        rospy.loginfo(f"node_kill: after {name}: {result.summary()}")
        self.assertTrue(result.planned, f"after {name} was respawned: {result.summary()}")
        self.assertTrue(result.reached, f"after {name} was respawned: {result.summary()}")
        self.assertTrue(result.at_rest, result.summary())
        self.assertEqual(self.mission.collisions, 0, "the simulator reported a collision")

    def test_kill_each_node_in_turn(self):
        for name in rospy.get_param("~nodes"):
            self.kill_during_mission(name)


if __name__ == "__main__":
    rostest.rosrun("diff_drive_nav", "node_kill", NodeKill)
