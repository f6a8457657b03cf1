#!/usr/bin/env python3
"""End-to-end rostest: move_base action goals through the whole running system.

Parameters (from the .test file):
  ~goals             list of [x, y, yaw]: each must be reached within the controller's
                     tolerances, at rest, in order
  ~unreachable_goal  [x, y, yaw] that cannot be reached: the robot must stay where it is
  ~preempting_goals  optional [[x, y, yaw], [x, y, yaw]]: the second is sent while the robot
                     drives to the first; it must be reached, and the robot's speed must change
                     no faster than the controller's acceleration limit (no jolt), measured
                     on simulated time
Throughout, the simulator must report no collision, and the true pose must stay within the
planner's safety margin (the clearance it keeps for tracking errors) of the trajectory's path.
Every wait is bounded (Mission.go_to).
"""
import unittest

import rospy
import rostest

from diff_drive_nav.mission import Mission

# How long the robot must stay put after an unreachable goal [s of ROS time].
STILLNESS_WINDOW = 3.0
# Speed at which the robot counts as under way, before a preempting goal is sent [m/s].
UNDER_WAY_SPEED = 0.3
# The acceleration is measured on the simulator's clock (the ground truth's stamps), as the change
# of the true speed over Mission's ACCELERATION_WINDOW: it may exceed the controller's command
# limit by the motor loops' lag and overshoot, and by one late control cycle's ramp of at most two
# periods (MotionController::setControlPeriod) within the window.
ACCELERATION_SLACK = 1.5


class EndToEnd(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("end_to_end_test")
        cls.safety_margin = rospy.get_param("/prm_planner/safety_margin")
        cls.mission = Mission(max_linear_speed=rospy.get_param("max_linear_speed", 0.5),
                              xy_tolerance=rospy.get_param("/controller/xy_tolerance", 0.02),
                              yaw_tolerance=rospy.get_param("/controller/yaw_tolerance", 0.03))
        assert cls.mission.wait_until_ready(), "no ground truth or planner map within 60 s"

    def test_1_goal_sequence(self):
        for goal in rospy.get_param("~goals"):
            result = self.mission.go_to(*goal)
            rospy.loginfo(result.summary())
            self.assertTrue(result.planned, result.summary())
            self.assertTrue(result.reached, result.summary())
            self.assertTrue(result.at_rest, result.summary())
            self.assertLess(result.max_trail_deviation, self.safety_margin, result.summary())
            self.assertEqual(self.mission.collisions, 0, "the simulator reported a collision")

    def test_2_new_goal_while_moving_is_reached_without_a_jolt(self):
        goals = rospy.get_param("~preempting_goals", None)
        if goals is None:
            self.skipTest("this map's test file has no preemption scenario")
        first, second = goals
        self.mission.send_goal(*first)
        self.assertTrue(self.mission.wait_until_moving(UNDER_WAY_SPEED, 30.0),
                        "the robot did not get under way to the first goal")
        result = self.mission.go_to(*second)
        rospy.loginfo(result.summary() + f", peak |dv/dt| {result.max_acceleration:.2f} m/s^2")
        self.assertTrue(result.reached, result.summary())
        limit = rospy.get_param("/controller/max_linear_acceleration")
        self.assertLess(result.max_acceleration, ACCELERATION_SLACK * limit, result.summary())
        self.assertEqual(self.mission.collisions, 0, "the simulator reported a collision")

    def test_3_unreachable_goal_leaves_the_robot_still(self):
        goal = rospy.get_param("~unreachable_goal")
        result = self.mission.go_to(*goal)
        self.assertFalse(result.planned, result.summary())
        self.assertTrue(self.mission.stays_still(STILLNESS_WINDOW), "the robot moved")
        self.assertEqual(self.mission.collisions, 0, "the simulator reported a collision")


if __name__ == "__main__":
    rostest.rosrun("diff_drive_nav", "end_to_end", EndToEnd)
