#!/usr/bin/env python3
"""rostest: a plan whose trajectory the controller never took up is planned again from where
the robot stands, not sent again as it was.

The trajectory generator is killed (SIGKILL; the launch file respawns it) and a move_base goal
is sent at once: its plan reaches no generator. Teleop (cmd_mux) then drives the robot on, more
than the 0.3 m from which the generator refuses a plan from rest that does not start at the
robot. The same plan sent once more would be refused; move_base, after half its
controller_timeout without the trajectory taken up (the .test raises it to 20 s, so that the
respawn is in time on a loaded machine), plans once more from the robot's pose. Asserted: the
second /plan starts where the robot stands, the goal SUCCEEDED, the robot at the goal within
the controller's xy_tolerance, no collision. Simulated time; every wait is bounded.
"""
import math
import os
import signal
import unittest

import actionlib
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from move_base_msgs.msg import MoveBaseAction
from nav_msgs.msg import Path

from diff_drive_nav.rostest_fixture import (TopicRecorder, TwistStream, controller_mission,
                                            move_base_goal, node_pid, wait_until)

GENERATOR = "/trajectory_generator"
GOAL = (3.0, 1.5)  # in the start room of the default map, 2 m ahead of the start (1.0, 1.0)
TELEOP_SPEED = 0.3  # [m/s]
TELEOP_DISTANCE = 0.6  # [m], beyond the generator's 0.3 m
PLAN_TIMEOUT = 10.0  # [s] simulated
RESULT_TIMEOUT = 90.0  # [s] simulated, from the goal: the 10 s wait, the replan, the drive
START_TOLERANCE = 0.05  # a plan's first pose is the robot's position [m]


def first_position(path):
    p = path.poses[0].pose.position
    return p.x, p.y


class UntakenPlan(unittest.TestCase):
    def test_a_plan_refused_after_the_robot_moved_is_replanned_from_where_it_stands(self):
        rospy.init_node("move_base_untaken_plan_test")
        mission = controller_mission()
        self.assertTrue(mission.wait_until_ready(), "the system did not come up")
        client = actionlib.SimpleActionClient("move_base", MoveBaseAction)
        self.assertTrue(client.wait_for_server(rospy.Duration(30.0)), "no move_base server")
        plans = TopicRecorder("/plan", Path)
        teleop = TwistStream("/teleop/cmd_vel")
        start = mission.pose()

        _, pid = node_pid(GENERATOR)
        self.assertIsNotNone(pid, "no pid for the trajectory generator")
        os.kill(pid, signal.SIGKILL)
        client.send_goal(move_base_goal(*GOAL))
        self.assertTrue(wait_until(lambda: plans.messages, PLAN_TIMEOUT), "no /plan")
        first = first_position(plans.messages[0])
        self.assertLess(math.dist(first, start[:2]), START_TOLERANCE, "the first plan's start")

        teleop.command(TELEOP_SPEED)
        moved = wait_until(lambda: math.dist(mission.pose()[:2], start[:2]) > TELEOP_DISTANCE,
                           PLAN_TIMEOUT)
        teleop.command(None)
        teleop.stop()
        self.assertTrue(moved, "teleop did not move the robot")
        self.assertEqual(len(plans.messages), 1, "replanned before the robot had moved")

        self.assertTrue(client.wait_for_result(rospy.Duration(RESULT_TIMEOUT)), "no result")
        self.assertEqual(client.get_state(), GoalStatus.SUCCEEDED, client.get_goal_status_text())
        _, new_pid = node_pid(GENERATOR)
        self.assertNotEqual(new_pid, pid, "the generator was not respawned")
        self.assertGreaterEqual(len(plans.messages), 2, "no second /plan")
        second = first_position(plans.messages[1])
        self.assertGreater(math.dist(second, first), TELEOP_DISTANCE - START_TOLERANCE,
                           f"the second plan starts at {second}, where the first did")
        x, y, _ = mission.pose()
        self.assertLess(math.dist((x, y), GOAL), mission.xy_tolerance, "not at the goal")
        self.assertEqual(mission.collisions, 0, "collision")


if __name__ == "__main__":
    rostest.rosrun("diff_drive_nav", "move_base_untaken_plan", UntakenPlan)
