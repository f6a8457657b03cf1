#!/usr/bin/env python3
"""rostest: the move_base server's bounded recovery and move_base/clear_costmaps.

An obstacle that stays on the straight path to the goal: the robot stops before it; once it has
stood ~max_blocked_time (3 s here), the server clears the marked obstacles and replans ONCE; the
next time the goal ends ABORTED with the reason, the robot at rest, no collision and exactly two
plans (never a loop). move_base/clear_costmaps makes the controller's /obstacle_map the static
/map again. Every wait is bounded; simulated time.
"""
import unittest

import actionlib
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from move_base_msgs.msg import MoveBaseAction
from std_srvs.srv import Empty
from visualization_msgs.msg import MarkerArray

from diff_drive_nav.rostest_fixture import ObstacleScenario, box_marker, move_base_goal, wait_until

RESULT_TIMEOUT = 120.0  # [s] wall


class MoveBaseRecovery(ObstacleScenario, unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.set_up_scenario("move_base_recovery_test")

    def is_static_map(self, grid):
        return list(grid.data) == list(self.map.data)

    def test_1_an_obstacle_that_stays_ends_the_goal_after_one_recovery(self):
        crate = box_marker("crate", 2.6, 1.0, 0.3, 0.3, 0.3)
        self.obstacles.publish(MarkerArray(markers=[crate]))
        client = actionlib.SimpleActionClient("move_base", MoveBaseAction)
        self.assertTrue(client.wait_for_server(rospy.Duration(30.0)))
        self.plans.clear()
        self.obstacle_maps.clear()
        client.send_goal(move_base_goal(3.3, 1.0))
        self.assertTrue(client.wait_for_result(rospy.Duration(RESULT_TIMEOUT)), "no result")
        text = client.get_goal_status_text()
        self.assertEqual(client.get_state(), GoalStatus.ABORTED, text)
        self.assertIn("blocked by an obstacle for more than max_blocked_time = 3 s", text)
        self.assertIn("obstacles cleared, goal replanned once", text)
        with self.lock:
            # The plan and the recovery's plan, nothing more; the recovery cleared the marks.
            self.assertEqual(len([p for p in self.plans.messages if p.poses]), 2)
            self.assertTrue(any(self.is_static_map(m) for m in self.obstacle_maps.messages))
        # Stopped before the crate (its near side at x = 2.45 m, robot radius 0.2 m).
        x, _, _ = self.mission.pose()
        self.assertLess(x, 2.25)
        self.assertTrue(self.mission.stays_still(1.0), "the robot moved after the abort")
        self.assertEqual(self.mission.collisions, 0, "the simulator reported a collision")

    def test_2_clear_costmaps_gives_the_controller_the_static_map_again(self):
        self.obstacle_maps.clear()
        rospy.wait_for_service("/move_base/clear_costmaps", 30.0)
        rospy.ServiceProxy("/move_base/clear_costmaps", Empty)()
        self.assertTrue(wait_until(lambda: any(self.is_static_map(m)
                                               for m in self.obstacle_maps.messages), 10.0,
                                   self.lock),
                        "no /obstacle_map equal to /map after clear_costmaps")


if __name__ == "__main__":
    rostest.rosrun("diff_drive_nav", "move_base_recovery", MoveBaseRecovery)
