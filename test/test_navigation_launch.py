#!/usr/bin/env python3
"""rostest of navigation.launch on a stand-in base (test/navigation.test): the stack must talk
to the base under the names it was given and nothing else, and drive it to its goals.

- the controller publishes on the base's cmd_vel topic and reads the base's scan topic; nothing
  of the stack uses /cmd_vel or /scan, and no simulator-only part (motor_driver,
  robot_state_publisher) is running;
- the controller and the planner follow the base frame given (base_footprint: there is no
  base_link at all, so a wrong frame leaves the robot without a pose and it never moves);
- each goal of ~goals, sent to the move_base action, is reached within the controller's
  tolerances, at rest, without a collision.
Every wait is bounded.
"""
import unittest

import rosgraph
import rospy
import rostest

from diff_drive_nav.rostest_fixture import controller_mission, drive_to_goals


def system_state():
    """{topic: set of publishers}, {topic: set of subscribers}, node names."""
    master = rosgraph.Master("/test_navigation_launch")
    publishers, subscribers, _ = master.getSystemState()
    pubs = {topic: set(nodes) for topic, nodes in publishers}
    subs = {topic: set(nodes) for topic, nodes in subscribers}
    nodes = set().union(*pubs.values(), *subs.values())
    return pubs, subs, nodes


class NavigationLaunch(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_navigation_launch")
        cls.mission = controller_mission()
        assert cls.mission.wait_until_ready(), "no ground truth or planner map within 60 s"

    def test_1_wired_to_the_base_names(self):
        deadline = rospy.get_time() + 30.0
        while True:
            pubs, subs, nodes = system_state()
            wired = ("/controller" in pubs.get("/base/cmd_vel", set())
                     and "/controller" in subs.get("/base/scan", set()))
            if wired or rospy.get_time() > deadline:
                break
            rospy.sleep(0.2)
        self.assertIn("/controller", pubs.get("/base/cmd_vel", set()),
                      "the controller does not publish the base's cmd_vel_topic")
        self.assertIn("/controller", subs.get("/base/scan", set()),
                      "the controller does not read the base's scan_topic")
        self.assertNotIn("/cmd_vel", pubs, "something publishes /cmd_vel")
        self.assertNotIn("/scan", subs, "something reads /scan")
        for node in ("/motor_driver", "/robot_state_publisher"):
            self.assertNotIn(node, nodes, f"{node} runs: navigation.launch must not start it")
        self.assertEqual(rospy.get_param("/controller/base_frame"), "base_footprint")
        self.assertEqual(rospy.get_param("/prm_planner/robot_frame"), "base_footprint")
        self.assertEqual(rospy.get_param("/move_base/robot_frame"), "base_footprint")

    def test_2_goals_reached(self):
        drive_to_goals(self, self.mission, rospy.get_param("~goals"), at_rest=True)


if __name__ == "__main__":
    rostest.rosrun("diff_drive_nav", "navigation_launch", NavigationLaunch)
