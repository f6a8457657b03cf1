#!/usr/bin/env python3
"""rostest: obstacles marked from the scan are forgotten when they have gone.

A cage of four boxes around the robot's start cuts it off from its goal (close by, so the laser
sees every side of it densely). The robot stops before its east side;
the controller marks it on /obstacle_map; the server's detour finds no path, so the recovery
runs once (marks cleared, goal replanned), the robot stops again, the detour fails again, and
the goal ends ABORTED naming the reason, after exactly two plans. Then the cage is removed: the
next scans see through the marked cells, /obstacle_map is /map again without any clear request,
and the same goal is reached. Every wait is bounded; simulated time.
"""
import unittest

import actionlib
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from move_base_msgs.msg import MoveBaseAction
from visualization_msgs.msg import Marker, MarkerArray

from diff_drive_nav.rostest_fixture import ObstacleScenario, box_marker, move_base_goal, wait_until

RESULT_TIMEOUT = 150.0  # [s] wall
GOAL = (3.3, 1.0)


class MoveBaseForget(ObstacleScenario, unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.set_up_scenario("move_base_forget_test")
        cls.client = actionlib.SimpleActionClient("move_base", MoveBaseAction)
        assert cls.client.wait_for_server(rospy.Duration(30.0))

    def marked(self, grid):
        return sum(1 for a, b in zip(grid.data, self.map.data) if a != b)

    def go(self):
        self.client.send_goal(move_base_goal(*GOAL))
        self.assertTrue(self.client.wait_for_result(rospy.Duration(RESULT_TIMEOUT)), "no result")
        return self.client.get_state(), self.client.get_goal_status_text()

    def cage(self):
        """Four boxes around the start (1, 1): 1.1 m x 1.1 m inside, 0.2 m thick."""
        boxes = [box_marker(name, x, y, sx, sy, 0.4)
                 for name, x, y, sx, sy in (("east", 1.65, 1.0, 0.2, 1.5),
                                            ("west", 0.35, 1.0, 0.2, 1.5),
                                            ("north", 1.0, 1.65, 1.5, 0.2),
                                            ("south", 1.0, 0.35, 1.5, 0.2))]
        self.obstacles.publish(MarkerArray(markers=boxes))

    def test_1_no_way_past_the_obstacle_aborts_after_one_recovery(self):
        self.cage()
        self.plans.clear()
        state, text = self.go()
        self.assertEqual(state, GoalStatus.ABORTED, text)
        self.assertIn("detour around an obstacle: no plan", text)
        self.assertIn("no path", text)
        with self.lock:
            self.assertEqual(len([p for p in self.plans.messages if p.poses]), 2,
                             "not one recovery")
            self.assertGreater(self.marked(self.obstacle_maps.latest), 40,
                               "the cage is not marked")
        self.assertTrue(self.mission.stays_still(1.0), "the robot moved after the abort")
        self.assertEqual(self.mission.collisions, 0, "the simulator reported a collision")

    def test_2_the_cage_removed_is_forgotten_and_the_goal_reached(self):
        self.obstacle_maps.clear()
        self.obstacles.publish(MarkerArray(markers=[Marker(action=Marker.DELETEALL)]))
        # No clear request: the scans that now see through the marked cells clear them.
        self.assertTrue(wait_until(lambda: self.obstacle_maps.messages
                                   and self.marked(self.obstacle_maps.messages[-1]) == 0, 30.0,
                                   self.lock),
                        "the marks stay on /obstacle_map")
        state, text = self.go()
        self.assertEqual(state, GoalStatus.SUCCEEDED, text)
        self.assertEqual(self.mission.collisions, 0, "the simulator reported a collision")


if __name__ == "__main__":
    rostest.rosrun("diff_drive_nav", "move_base_forget", MoveBaseForget)
