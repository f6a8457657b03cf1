#!/usr/bin/env python3
"""rostest: the move_base server's bounded recovery and move_base/clear_costmaps.

An obstacle that stays on the straight path to the goal: the robot stops before it; once it has
stood ~max_blocked_time (3 s here), the server clears the marked obstacles and replans ONCE; the
next time the goal ends ABORTED with the reason, the robot at rest, no collision and exactly two
plans (never a loop). move_base/clear_costmaps makes the controller's /obstacle_map the static
/map again. Every wait is bounded; simulated time.
"""
import math
import threading
import unittest

import actionlib
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import Pose
from move_base_msgs.msg import MoveBaseAction, MoveBaseGoal
from nav_msgs.msg import OccupancyGrid, Path
from std_srvs.srv import Empty
from visualization_msgs.msg import Marker, MarkerArray

from diff_drive_nav.mission import Mission

RESULT_TIMEOUT = 120.0  # [s] wall


class MoveBaseRecovery(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("move_base_recovery_test")
        cls.mission = Mission(max_linear_speed=rospy.get_param("max_linear_speed", 0.5))
        assert cls.mission.wait_until_ready(), "no ground truth, planner map or move_base server"
        cls.lock = threading.Lock()
        cls.plans = []
        cls.obstacle_maps = []
        cls.map = rospy.wait_for_message("/map", OccupancyGrid, 30.0)
        rospy.Subscriber("/plan", Path, cls.on_plan)
        rospy.Subscriber("/obstacle_map", OccupancyGrid, cls.on_obstacle_map)
        cls.obstacles = rospy.Publisher("/simulator/obstacle_updates", MarkerArray, queue_size=1,
                                        latch=True)

    @classmethod
    def on_plan(cls, msg):
        with cls.lock:
            cls.plans.append(msg)

    @classmethod
    def on_obstacle_map(cls, msg):
        with cls.lock:
            cls.obstacle_maps.append(msg)

    def wait_until(self, condition, timeout):
        deadline = rospy.get_time() + timeout
        while not rospy.is_shutdown() and rospy.get_time() < deadline:
            with self.lock:
                if condition():
                    return True
            rospy.sleep(0.05)
        return False

    def is_static_map(self, grid):
        return list(grid.data) == list(self.map.data)

    def test_1_an_obstacle_that_stays_ends_the_goal_after_one_recovery(self):
        crate = Marker(ns="crate", type=Marker.CUBE, action=Marker.ADD)
        crate.header.frame_id = "map"
        crate.pose = Pose()
        crate.pose.position.x, crate.pose.position.y = 2.6, 1.0
        crate.pose.orientation.w = 1.0
        crate.scale.x = crate.scale.y = crate.scale.z = 0.3
        self.obstacles.publish(MarkerArray(markers=[crate]))
        client = actionlib.SimpleActionClient("move_base", MoveBaseAction)
        self.assertTrue(client.wait_for_server(rospy.Duration(30.0)))
        with self.lock:
            self.plans.clear()
            self.obstacle_maps.clear()
        goal = MoveBaseGoal()
        goal.target_pose.header.frame_id = "map"
        goal.target_pose.pose.position.x, goal.target_pose.pose.position.y = 3.3, 1.0
        goal.target_pose.pose.orientation.w = 1.0
        client.send_goal(goal)
        self.assertTrue(client.wait_for_result(rospy.Duration(RESULT_TIMEOUT)), "no result")
        text = client.get_goal_status_text()
        self.assertEqual(client.get_state(), GoalStatus.ABORTED, text)
        self.assertIn("blocked by an obstacle for more than max_blocked_time = 3 s", text)
        self.assertIn("obstacles cleared, goal replanned once", text)
        with self.lock:
            # The plan and the recovery's plan, nothing more; the recovery cleared the marks.
            self.assertEqual(len([p for p in self.plans if p.poses]), 2)
            self.assertTrue(any(self.is_static_map(m) for m in self.obstacle_maps))
        # Stopped before the crate (its near side at x = 2.45 m, robot radius 0.2 m).
        x, _, _ = self.mission.pose()
        self.assertLess(x, 2.25)
        self.assertTrue(self.mission.stays_still(1.0), "the robot moved after the abort")
        self.assertEqual(self.mission.collisions, 0, "the simulator reported a collision")

    def test_2_clear_costmaps_gives_the_controller_the_static_map_again(self):
        with self.lock:
            self.obstacle_maps.clear()
        rospy.wait_for_service("/move_base/clear_costmaps", 30.0)
        rospy.ServiceProxy("/move_base/clear_costmaps", Empty)()
        self.assertTrue(self.wait_until(lambda: any(self.is_static_map(m)
                                                    for m in self.obstacle_maps), 10.0),
                        "no /obstacle_map equal to /map after clear_costmaps")


if __name__ == "__main__":
    rostest.rosrun("diff_drive_nav", "move_base_recovery", MoveBaseRecovery)
