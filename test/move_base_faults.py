#!/usr/bin/env python3
"""rostest: the move_base server's "pose lost" and "controller fault" aborts, provoked for real.

The simulator does not publish map -> odom here (move_base_faults_params.yaml): this test is the
localisation, publishing map -> odom on /tf, the odom frame's true place (the initial pose),
until it stops mid-goal. The goal must then end ABORTED naming the lost pose within a bounded
time, the robot at rest. Then, with the pose back, a new goal, and the controller node killed
mid-goal: ABORTED naming the controller fault, the robot at rest (the motor driver's cmd_timeout).
Every wait is bounded; simulated time.
"""
import math
import threading
import unittest

import actionlib
import rosnode
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import TransformStamped
from move_base_msgs.msg import MoveBaseAction, MoveBaseGoal
from tf2_msgs.msg import TFMessage

from diff_drive_nav.mission import Mission

RESULT_TIMEOUT = 20.0  # [s] simulated, from the fault to the result
MOVING_TIMEOUT = 30.0  # [s] simulated, from the goal to the robot driving
MAP_TO_ODOM_RATE = 20.0  # [Hz]


class MoveBaseFaults(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("move_base_faults_test")
        cls.localised = threading.Event()
        cls.localised.set()
        cls.tf = rospy.Publisher("/tf", TFMessage, queue_size=10)
        # The odom frame is where the robot started (the simulator's odometry origin).
        x, y = rospy.get_param("/simulator/x"), rospy.get_param("/simulator/y")
        theta = rospy.get_param("/simulator/theta")
        cls.map_to_odom = TransformStamped()
        cls.map_to_odom.header.frame_id = "map"
        cls.map_to_odom.child_frame_id = "odom"
        cls.map_to_odom.transform.translation.x = x
        cls.map_to_odom.transform.translation.y = y
        cls.map_to_odom.transform.rotation.z = math.sin(theta / 2.0)
        cls.map_to_odom.transform.rotation.w = math.cos(theta / 2.0)
        threading.Thread(target=cls.publish_map_to_odom, daemon=True).start()
        cls.mission = Mission(max_linear_speed=rospy.get_param("max_linear_speed", 0.5))
        assert cls.mission.wait_until_ready(), "no ground truth, planner map or move_base server"
        cls.client = actionlib.SimpleActionClient("move_base", MoveBaseAction)
        assert cls.client.wait_for_server(rospy.Duration(30.0)), "no move_base server"

    @classmethod
    def publish_map_to_odom(cls):
        rate = rospy.Rate(MAP_TO_ODOM_RATE)
        last = rospy.Time()
        while not rospy.is_shutdown():
            now = rospy.get_rostime()
            if cls.localised.is_set() and now > last:  # no stamp 0 (no /clock yet), no repeat
                cls.map_to_odom.header.stamp = last = now
                try:
                    cls.tf.publish(TFMessage(transforms=[cls.map_to_odom]))
                except rospy.ROSException:
                    return  # shutting down: /tf closed
            try:
                rate.sleep()
            except rospy.ROSInterruptException:
                return

    def send_goal(self, x, y):
        goal = MoveBaseGoal()
        goal.target_pose.header.frame_id = "map"
        goal.target_pose.pose.position.x, goal.target_pose.pose.position.y = x, y
        goal.target_pose.pose.orientation.w = 1.0
        self.client.send_goal(goal)

    def drive_then(self, x, y, fault):
        """Sends a goal, waits until the robot drives, provokes fault(); returns the result."""
        self.send_goal(x, y)
        self.assertTrue(self.mission.wait_until_moving(0.1, MOVING_TIMEOUT),
                        f"the robot did not start for the goal ({x}, {y}): "
                        f"{self.client.get_goal_status_text()}")
        self.assertEqual(self.client.get_state(), GoalStatus.ACTIVE)
        fault()
        self.assertTrue(self.client.wait_for_result(rospy.Duration(RESULT_TIMEOUT)),
                        f"no result within {RESULT_TIMEOUT} s of the fault")
        return self.client.get_state(), self.client.get_goal_status_text()

    def test_1_pose_lost_mid_goal_aborts_naming_it(self):
        state, text = self.drive_then(3.3, 1.0, self.localised.clear)
        self.assertEqual(state, GoalStatus.ABORTED, text)
        self.assertIn("pose lost", text)
        self.assertIn("map -> base_link", text)
        self.assertIn("pose_timeout = 3 s", text)
        self.assertTrue(self.mission.stays_still(1.0), "the robot moved after the abort")
        self.assertEqual(self.mission.collisions, 0, "the simulator reported a collision")
        self.localised.set()  # the pose is back for the next test

    def test_2_controller_killed_mid_goal_aborts_naming_it(self):
        def kill_controller():
            _, failed = rosnode.kill_nodes(["/controller"])
            self.assertEqual(failed, [], "rosnode kill /controller failed")

        state, text = self.drive_then(3.3, 1.0, kill_controller)
        self.assertEqual(state, GoalStatus.ABORTED, text)
        self.assertIn("controller fault", text)
        self.assertIn("no ~state from the controller", text)
        self.assertIn("controller_timeout = 5 s", text)
        self.assertTrue(self.mission.stays_still(1.0), "the robot moved after the abort")
        self.assertEqual(self.mission.collisions, 0, "the simulator reported a collision")


if __name__ == "__main__":
    rostest.rosrun("diff_drive_nav", "move_base_faults", MoveBaseFaults)
