#!/usr/bin/env python3
"""rostest of the controller's live tuning (dynamic_reconfigure, test/controller_reconfigure.test):

- the server starts from what the node runs with (max_linear_speed 0.4 of the launch file, the
  gains of config/controller.yaml), not from the .cfg defaults;
- an unstable gain (k_alpha < k_rho) and a zero tolerance are refused: the reply keeps the old
  values and the log names the rule;
- an accepted max_linear_speed of 0.2 m/s bounds the commands of the next task: a 2 m
  point-to-point goal (k_rho rho would ask for 2 m/s) is reached with cmd_vel at most 0.2 m/s,
  and it gets near that limit.
Every wait is bounded.
"""
import math
import threading
import unittest

import dynamic_reconfigure.client
import rospy
import rostest
from geometry_msgs.msg import PoseStamped, Twist
from rosgraph_msgs.msg import Log

from diff_drive_nav.msg import ControllerState

WAIT = 40.0  # [s of ROS time]


class ControllerReconfigure(unittest.TestCase):
    def test_live_tuning(self):
        rospy.init_node("test_controller_reconfigure")
        lock = threading.Lock()
        errors, speeds, states = [], [], []
        rospy.Subscriber("/rosout", Log, lambda m: m.level >= Log.ERROR and errors.append(m.msg))
        rospy.Subscriber("cmd_vel", Twist, lambda m: speeds.append(abs(m.linear.x)))
        rospy.Subscriber("controller/state", ControllerState, lambda m: states.append(m))
        client = dynamic_reconfigure.client.Client("/controller", timeout=30.0)

        start = client.get_configuration(timeout=10.0)
        self.assertAlmostEqual(start["max_linear_speed"], 0.4)
        self.assertAlmostEqual(start["k_rho"], 1.0)
        self.assertAlmostEqual(start["k_alpha"], 3.0)
        self.assertAlmostEqual(start["xy_tolerance"], 0.02)

        reply = client.update_configuration({"k_alpha": 0.5})  # k_alpha - k_rho < 0: unstable
        self.assertAlmostEqual(reply["k_alpha"], 3.0, msg="the unstable gain was taken")
        reply = client.update_configuration({"xy_tolerance": 0.0})
        self.assertAlmostEqual(reply["xy_tolerance"], 0.02, msg="a zero tolerance was taken")
        deadline = rospy.get_time() + 5.0
        while len([e for e in errors if "reconfigure refused" in e]) < 2:
            self.assertLess(rospy.get_time(), deadline, f"no refusal in the log: {errors}")
            rospy.sleep(0.1)
        refusals = [e for e in errors if "reconfigure refused" in e]
        self.assertIn("k_alpha", refusals[0])
        self.assertIn("xy_tolerance", refusals[1])

        reply = client.update_configuration({"max_linear_speed": 0.2})
        self.assertAlmostEqual(reply["max_linear_speed"], 0.2)
        self.assertAlmostEqual(reply["k_alpha"], 3.0)

        goal_pub = rospy.Publisher("controller/goal", PoseStamped, queue_size=1, latch=True)
        goal = PoseStamped()
        goal.header.frame_id = "map"
        goal.header.stamp = rospy.Time.now()
        goal.pose.position.x, goal.pose.position.y = 3.0, 1.0
        goal.pose.orientation.w = 1.0
        sent = rospy.Time.now()
        del speeds[:]
        goal_pub.publish(goal)
        deadline = rospy.get_time() + WAIT
        while not (states and states[-1].goal_reached and states[-1].header.stamp > sent):
            self.assertLess(rospy.get_time(), deadline, "the goal was not reached")
            rospy.sleep(0.1)
        with lock:
            top = max(speeds)
        self.assertLessEqual(top, 0.2 + 1e-9, "cmd_vel beyond the reconfigured limit")
        self.assertGreater(top, 0.15, f"never near the limit (top {top:.3f} m/s)")
        self.assertTrue(math.isfinite(top))


if __name__ == "__main__":
    rostest.rosrun("diff_drive_nav", "controller_reconfigure", ControllerReconfigure)
