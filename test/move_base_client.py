#!/usr/bin/env python3
"""rostest: the move_base action server with the real Python clients.

actionlib.SimpleActionClient exactly as the ROS tutorial "Sending simple navigation goals"
uses it (send_goal, wait_for_result, get_state), a goal in another frame, goals rejected at once
with the reason (in a wall, off the map, NaN, zero-length and tilted quaternions, unknown frame)
while nothing moves, `rostopic pub` on move_base/goal, /move_base_simple/goal as a goal of the
same server (planned once), and the waypoint action. Every wait is bounded; the robot's state is
measured on the simulator's ground truth (simulated time).
"""
import math
import statistics
import subprocess
import threading
import unittest

import actionlib
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import PoseStamped
from move_base_msgs.msg import MoveBaseAction, MoveBaseActionResult, MoveBaseGoal
from nav_msgs.msg import Path

from diff_drive_nav.mission import Mission, yaw_of
from diff_drive_nav.msg import (ControllerState, FollowWaypointsAction, FollowWaypointsGoal,
                                NavigationProgress)

# Wall-clock bounds of the waits [s] (simulated time runs at 2x; the machine may be loaded).
DRIVE_TIMEOUT = 90.0
REJECT_TIMEOUT = 10.0
SETTLE_TIMEOUT = 20.0  # [s] of simulated time
# The required feedback rate [Hz].
MIN_FEEDBACK_RATE = 5.0
# The robot counts as not moved within [m].
STILL_DISTANCE = 0.01
# The trajectory is under way at an intermediate waypoint: faster than this [m/s].
UNDER_WAY_SPEED = 0.1


def pose_stamped(x, y, yaw=0.0, frame="map"):
    goal = PoseStamped()
    goal.header.frame_id = frame
    goal.header.stamp = rospy.Time.now()
    goal.pose.position.x = x
    goal.pose.position.y = y
    goal.pose.orientation.z = math.sin(yaw / 2.0)
    goal.pose.orientation.w = math.cos(yaw / 2.0)
    return goal


class MoveBaseClients(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("move_base_client_test")
        cls.xy_tolerance = rospy.get_param("/controller/xy_tolerance", 0.02)
        cls.yaw_tolerance = rospy.get_param("/controller/yaw_tolerance", 0.03)
        cls.mission = Mission(max_linear_speed=rospy.get_param("max_linear_speed", 0.5),
                              xy_tolerance=cls.xy_tolerance, yaw_tolerance=cls.yaw_tolerance)
        assert cls.mission.wait_until_ready(), "no ground truth, planner map or move_base server"
        cls.lock = threading.Lock()
        cls.plans = []
        cls.results = []
        cls.progress = []
        cls.states = []
        cls.current_goal = None
        rospy.Subscriber("/plan", Path, cls.on_plan)
        rospy.Subscriber("/move_base/result", MoveBaseActionResult, cls.on_result)
        rospy.Subscriber("/move_base/progress", NavigationProgress, cls.on_progress)
        rospy.Subscriber("/move_base/current_goal", PoseStamped, cls.on_current_goal)
        rospy.Subscriber("/controller/state", ControllerState, cls.on_state)
        cls.trajectory_path = Path()
        rospy.Subscriber("/trajectory_generator/path", Path, cls.on_trajectory_path)

    @classmethod
    def on_plan(cls, msg):
        with cls.lock:
            cls.plans.append((rospy.get_rostime(), msg))

    @classmethod
    def on_result(cls, msg):
        with cls.lock:
            cls.results.append(msg)

    @classmethod
    def on_progress(cls, msg):
        with cls.lock:
            cls.progress.append(msg)

    @classmethod
    def on_current_goal(cls, msg):
        with cls.lock:
            cls.current_goal = msg

    @classmethod
    def on_trajectory_path(cls, msg):
        with cls.lock:
            cls.trajectory_path = msg

    @classmethod
    def on_state(cls, msg):
        with cls.lock:
            cls.states.append(msg)

    def wait_until(self, condition, timeout):
        deadline = rospy.Time.now() + rospy.Duration(timeout)
        wall_deadline = rospy.get_time() + timeout
        while not rospy.is_shutdown():
            with self.lock:
                if condition():
                    return True
            if rospy.Time.now() > deadline and rospy.get_time() > wall_deadline:
                return False
            rospy.sleep(0.05)
        return False

    def settle(self):
        """Waits (bounded) for a ground truth stamped after now that shows the robot at rest: on
        a loaded machine this process may read the truth late, and the robot coasts for a few
        centimetres after the controller's "reached"."""
        since = rospy.Time.now()
        ok = self.mission._wait_for(lambda: self.mission._truth.header.stamp >= since
                                    and self.mission._truth_at_rest(), SETTLE_TIMEOUT)
        self.assertTrue(ok, "the robot does not come to rest")

    def assert_at(self, x, y, yaw, what):
        self.settle()
        px, py, pyaw = self.mission.pose()
        self.assertLess(math.hypot(px - x, py - y), self.xy_tolerance,
                        f"{what}: at ({px:.3f}, {py:.3f}), not ({x}, {y})")
        self.assertLess(abs(math.remainder(pyaw - yaw, 2 * math.pi)), self.yaw_tolerance, what)

    # ---------------------------------------------------------------------------------------
    def test_1_tutorial_client_reaches_the_goal_with_feedback(self):
        # As the tutorial "Sending simple navigation goals" (with a bounded wait).
        client = actionlib.SimpleActionClient("move_base", MoveBaseAction)
        self.assertTrue(client.wait_for_server(rospy.Duration(30.0)))
        goal = MoveBaseGoal()
        goal.target_pose.header.frame_id = "map"
        goal.target_pose.header.stamp = rospy.Time.now()
        goal.target_pose.pose.position.x = 2.5
        goal.target_pose.pose.position.y = 1.0
        goal.target_pose.pose.orientation.w = 2.0  # not normalised: move_base normalises it
        feedback = []
        with self.lock:
            self.progress.clear()
            self.states.clear()
        client.send_goal(goal, feedback_cb=lambda f: feedback.append((rospy.get_rostime(), f)))
        self.assertTrue(client.wait_for_result(rospy.Duration(DRIVE_TIMEOUT)), "no result")
        self.assertEqual(client.get_state(), GoalStatus.SUCCEEDED, client.get_goal_status_text())
        self.assert_at(2.5, 1.0, 0.0, "tutorial goal")
        # Feedback: base_position in the goal's frame, at >= 5 Hz of simulated time.
        self.assertGreater(len(feedback), 10)
        self.assertTrue(all(f.base_position.header.frame_id == "map" for _, f in feedback))
        gaps = [(b[0] - a[0]).to_sec() for a, b in zip(feedback, feedback[1:])]
        self.assertLessEqual(statistics.median(gaps), 1.0 / MIN_FEEDBACK_RATE, gaps)
        last = feedback[-1][1].base_position.pose.position
        self.assertLess(math.hypot(last.x - 2.5, last.y - 1.0), 0.1)
        # move_base/current_goal is the goal; move_base/progress counts down to it.
        with self.lock:
            self.assertIsNotNone(self.current_goal)
            self.assertAlmostEqual(self.current_goal.pose.position.x, 2.5)
            self.assertAlmostEqual(yaw_of(self.current_goal.pose.orientation), 0.0)
            driving = [p for p in self.progress if p.status == "driving"
                       and math.isfinite(p.distance_remaining)]
            self.assertGreater(len(driving), 5)
            self.assertGreater(driving[0].distance_remaining, 1.0)  # 1.5 m to go at the start
            self.assertLess(driving[-1].distance_remaining, driving[0].distance_remaining)
            self.assertTrue(all(p.time_remaining >= 0.0 and p.eta >= p.header.stamp
                                for p in driving))
            self.assertEqual(self.progress[-1].status, "succeeded")
            tracking = [s for s in self.states if s.phase == "tracking"]
            self.assertTrue(tracking, "no tracking phase on ~state")
            self.assertGreater(max(s.distance_remaining for s in tracking), 1.0)
            self.assertGreater(max(s.time_remaining for s in tracking), 1.0)

    def test_2_goal_in_the_robot_frame(self):
        client = actionlib.SimpleActionClient("move_base", MoveBaseAction)
        self.assertTrue(client.wait_for_server(rospy.Duration(30.0)))
        self.settle()
        x0, y0, yaw0 = self.mission.pose()
        goal = MoveBaseGoal(target_pose=pose_stamped(0.8, 0.0, 0.0, frame="base_link"))
        feedback = []
        client.send_goal(goal, feedback_cb=lambda f: feedback.append(f))
        self.assertTrue(client.wait_for_result(rospy.Duration(DRIVE_TIMEOUT)), "no result")
        self.assertEqual(client.get_state(), GoalStatus.SUCCEEDED, client.get_goal_status_text())
        # The goal was 0.8 m ahead of the robot when it was sent.
        self.assert_at(x0 + 0.8 * math.cos(yaw0), y0 + 0.8 * math.sin(yaw0), yaw0, "base_link goal")
        # Feedback in the goal's frame: base_link, where the robot is the origin.
        self.assertTrue(feedback)
        self.assertTrue(all(f.base_position.header.frame_id == "base_link" for f in feedback))
        self.assertLess(abs(feedback[-1].base_position.pose.position.x), 0.05)

    def test_2b_a_goal_where_the_robot_stands_turns_it_on_the_spot(self):
        client = actionlib.SimpleActionClient("move_base", MoveBaseAction)
        self.assertTrue(client.wait_for_server(rospy.Duration(30.0)))
        self.settle()
        x0, y0, yaw0 = self.mission.pose()
        yaw = math.remainder(yaw0 + math.pi / 2, 2 * math.pi)
        client.send_goal(MoveBaseGoal(target_pose=pose_stamped(x0, y0, yaw)))
        self.assertTrue(client.wait_for_result(rospy.Duration(DRIVE_TIMEOUT)), "no result")
        self.assertEqual(client.get_state(), GoalStatus.SUCCEEDED, client.get_goal_status_text())
        self.assert_at(x0, y0, yaw, "turn on the spot")

    def test_3_bad_goals_are_rejected_at_once_and_nothing_moves(self):
        client = actionlib.SimpleActionClient("move_base", MoveBaseAction)
        self.assertTrue(client.wait_for_server(rospy.Duration(30.0)))
        self.settle()
        start = self.mission.pose()
        nan = float("nan")
        cases = [
            ("in a wall", pose_stamped(2.3, 2.9), "in an obstacle"),
            ("off the map", pose_stamped(-5.0, -5.0), "off the map"),
            ("NaN position", pose_stamped(nan, 1.0), "NaN"),
            ("NaN quaternion", pose_stamped(2.0, 1.0, nan), "NaN"),
            ("zero quaternion", pose_stamped(2.0, 1.0), "length close to zero"),
            ("tilted quaternion", pose_stamped(2.0, 1.0), "tilts the vertical axis"),
            ("unknown frame", pose_stamped(2.0, 1.0, frame="nowhere"), "unknown frame 'nowhere'"),
        ]
        cases[4][1].pose.orientation.w = 0.0
        q = cases[5][1].pose.orientation
        q.x, q.w = math.sin(math.pi / 4), math.cos(math.pi / 4)  # rolled by 90 degrees
        for name, target, reason in cases:
            client.send_goal(MoveBaseGoal(target_pose=target))
            self.assertTrue(client.wait_for_result(rospy.Duration(REJECT_TIMEOUT)),
                            f"{name}: no result")
            self.assertEqual(client.get_state(), GoalStatus.ABORTED, name)
            self.assertIn(reason, client.get_goal_status_text(), name)
            x, y, _ = self.mission.pose()
            self.assertLess(math.hypot(x - start[0], y - start[1]), STILL_DISTANCE, name)
        self.assertTrue(self.mission.stays_still(1.0), "the robot moved after a rejected goal")

    def test_4_rostopic_pub_on_move_base_goal(self):
        with self.lock:
            self.results.clear()
        goal = ("{header: {frame_id: map}, goal_id: {id: rostopic-goal-1}, goal: {target_pose: "
                "{header: {frame_id: map}, pose: {position: {x: 2.5, y: 1.0}, "
                "orientation: {w: 1.0}}}}}")
        # Latched and kept up until the result (not -1, which gives up after 3 s of wall time:
        # on a loaded machine the server's connection may come up later and the goal is lost).
        publisher = subprocess.Popen(["rostopic", "pub", "--latch", "/move_base/goal",
                                      "move_base_msgs/MoveBaseActionGoal", goal])

        def done():
            return any(r.status.goal_id.id == "rostopic-goal-1" for r in self.results)

        try:
            self.assertTrue(self.wait_until(done, DRIVE_TIMEOUT), "no result for the rostopic goal")
        finally:
            publisher.terminate()
            publisher.wait(timeout=30.0)
        with self.lock:
            result = [r for r in self.results if r.status.goal_id.id == "rostopic-goal-1"][0]
        self.assertEqual(result.status.status, GoalStatus.SUCCEEDED, result.status.text)
        self.assert_at(2.5, 1.0, 0.0, "rostopic goal")

    def test_5_move_base_simple_goal_is_a_goal_of_the_server_planned_once(self):
        with self.lock:
            self.results.clear()
            self.plans.clear()
        publisher = rospy.Publisher("/move_base_simple/goal", PoseStamped, queue_size=1)
        self.assertTrue(self.wait_until(lambda: publisher.get_num_connections() > 0, 10.0))
        publisher.publish(pose_stamped(2.0, 1.6, math.pi / 2))

        def done():
            return any(r.status.goal_id.id.startswith("move_base_simple") for r in self.results)

        self.assertTrue(self.wait_until(done, DRIVE_TIMEOUT), "no move_base result")
        with self.lock:
            result = [r for r in self.results if r.status.goal_id.id.startswith("move_base_simple")]
            self.assertEqual(result[0].status.status, GoalStatus.SUCCEEDED, result[0].status.text)
            # One plan: the server's; prm_planner did not plan the goal on its own as well.
            self.assertEqual(len([p for _, p in self.plans if p.poses]), 1)
            self.assertAlmostEqual(self.current_goal.pose.position.y, 1.6)
        self.assert_at(2.0, 1.6, math.pi / 2, "move_base_simple goal")

    def test_6_waypoints_are_driven_through_without_stopping(self):
        client = actionlib.SimpleActionClient("move_base/follow_waypoints", FollowWaypointsAction)
        self.assertTrue(client.wait_for_server(rospy.Duration(30.0)))
        waypoints = [(2.9, 2.4, 0.0), (4.2, 2.55, 0.0), (5.5, 2.6, 0.0)]
        goal = FollowWaypointsGoal(waypoints=[pose_stamped(*w) for w in waypoints])
        feedback = []

        def on_feedback(f):
            feedback.append(f)

        with self.lock:
            self.plans.clear()
        client.send_goal(goal, feedback_cb=on_feedback)
        self.assertTrue(client.wait_for_result(rospy.Duration(DRIVE_TIMEOUT)), "no result")
        self.assertEqual(client.get_state(), GoalStatus.SUCCEEDED, client.get_goal_status_text())
        result = client.get_result()
        self.assertEqual(result.waypoints_reached, 3)
        self.assertEqual(result.failed_waypoint, -1)
        self.assert_at(5.5, 2.6, 0.0, "last waypoint")
        # Indices in order.
        reached = [f.waypoints_reached for f in feedback]
        self.assertEqual(reached, sorted(reached))
        self.assertIn(1, reached)
        self.assertIn(2, reached)
        # The timed trajectory (~path, each pose stamped with its time) runs through each
        # intermediate waypoint under way: it does not stop there (the speed of the robot itself
        # there also depends on stale-data holds on a loaded machine, so it is not asserted).
        with self.lock:
            samples = [(p.header.stamp.to_sec(), p.pose.position.x, p.pose.position.y)
                       for p in self.trajectory_path.poses]
        self.assertGreater(len(samples), 10)
        for wx, wy, _ in waypoints[:-1]:
            k = min(range(len(samples) - 1),
                    key=lambda i: math.hypot(samples[i][1] - wx, samples[i][2] - wy))
            (t0, x0, y0), (t1, x1, y1) = samples[k], samples[k + 1]
            self.assertLess(math.hypot(x0 - wx, y0 - wy), 0.05, "the trajectory misses a waypoint")
            self.assertGreater(math.hypot(x1 - x0, y1 - y0) / (t1 - t0), UNDER_WAY_SPEED,
                               f"the trajectory stops at waypoint ({wx}, {wy})")
        # One plan through all of them (one spline).
        with self.lock:
            self.assertEqual(len([p for _, p in self.plans if p.poses]), 1)

    def test_7_a_waypoint_in_a_wall_is_named(self):
        client = actionlib.SimpleActionClient("move_base/follow_waypoints", FollowWaypointsAction)
        self.assertTrue(client.wait_for_server(rospy.Duration(30.0)))
        self.settle()
        start = self.mission.pose()
        goal = FollowWaypointsGoal(waypoints=[pose_stamped(6.0, 2.5), pose_stamped(2.3, 2.9),
                                              pose_stamped(3.0, 1.0)])
        client.send_goal(goal)
        self.assertTrue(client.wait_for_result(rospy.Duration(REJECT_TIMEOUT)), "no result")
        self.assertEqual(client.get_state(), GoalStatus.ABORTED)
        self.assertIn("waypoint 1 (2.30, 2.90)", client.get_goal_status_text())
        self.assertIn("in an obstacle", client.get_goal_status_text())
        self.assertEqual(client.get_result().failed_waypoint, 1)
        x, y, _ = self.mission.pose()
        self.assertLess(math.hypot(x - start[0], y - start[1]), STILL_DISTANCE)


if __name__ == "__main__":
    rostest.rosrun("diff_drive_nav", "move_base_client", MoveBaseClients)
