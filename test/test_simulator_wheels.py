#!/usr/bin/env python3
"""rostest of the simulator's mode wheels: true wheel angles in, the true pose out.

Both wheels turn in a fixed ratio (one curvature), first in 50 Hz messages, then after a
second of silence in one jump (as after a cut link). Turns of one curvature compose into one
arc, so the final ~ground_truth must be that arc from the start pose, computed from the total
wheel turns alone: s = r (turn_right + turn_left) / 2, dtheta = r (turn_right - turn_left) / 2l.
While the wheels turn, the true speed must be the wheels' (spread between messages), and the
simulator must not publish encoder /wheel_states of its own. Every wait is bounded.
"""
import math
import threading
import unittest

import rospy
import rostest
from nav_msgs.msg import Odometry
from sensor_msgs.msg import JointState

START = (1.0, 2.0, 0.5)   # test/simulator_wheels.test
RIGHT_STEP, LEFT_STEP = 0.2, 0.1  # per 20 ms message [rad]: 10 and 5 rad/s
MESSAGES = 50
JUMP_RIGHT, JUMP_LEFT = 2.0, 1.0  # the turn reported at once after the silence [rad]
WAIT = 20.0


def yaw_of(q):
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


class SimulatorWheels(unittest.TestCase):
    def test_true_pose_follows_the_wheels(self):
        rospy.init_node("test_simulator_wheels")
        r = rospy.get_param("wheel_radius")
        half_axle = rospy.get_param("wheel_separation") / 2.0
        lock = threading.Lock()
        truth = []
        wheel_states = []
        rospy.Subscriber("simulator/ground_truth", Odometry, lambda m: truth.append(m))
        rospy.Subscriber("wheel_states", JointState, lambda m: wheel_states.append(m))
        pub = rospy.Publisher("true_wheel_states", JointState, queue_size=100)
        deadline = rospy.get_time() + WAIT
        while (pub.get_num_connections() == 0 or not truth) and rospy.get_time() < deadline:
            rospy.sleep(0.05)
        self.assertTrue(truth, "no ground truth")
        self.assertGreater(pub.get_num_connections(), 0, "the simulator does not subscribe")

        angles = [0.0, 0.0]  # right, left

        def send():
            msg = JointState()
            msg.header.stamp = rospy.Time.now()
            msg.name = ["left_wheel_joint", "right_wheel_joint"]
            msg.position = [angles[1], angles[0]]
            pub.publish(msg)

        send()  # the reference
        rate = rospy.Rate(50)
        speeds = []
        for i in range(MESSAGES):
            rate.sleep()
            angles[0] += RIGHT_STEP
            angles[1] += LEFT_STEP
            send()
            if i >= MESSAGES // 2:
                with lock:
                    speeds.append(truth[-1].twist.twist.linear.x)
        rospy.sleep(1.0)
        angles[0] += JUMP_RIGHT
        angles[1] += JUMP_LEFT
        send()

        # At rest: the pose has not changed over the last 0.3 s.
        deadline = rospy.get_time() + WAIT
        while rospy.get_time() < deadline:
            rospy.sleep(0.3)
            a, b = truth[-15], truth[-1]
            if (a.pose.pose.position.x == b.pose.pose.position.x
                    and a.pose.pose.position.y == b.pose.pose.position.y
                    and b.header.stamp.to_sec() > rospy.get_time() - 0.5):
                break
        final = truth[-1].pose.pose

        turn_right, turn_left = angles
        s = r * (turn_right + turn_left) / 2.0
        dtheta = r * (turn_right - turn_left) / (2.0 * half_axle)
        x0, y0, theta0 = START
        x = x0 + s / dtheta * (math.sin(theta0 + dtheta) - math.sin(theta0))
        y = y0 - s / dtheta * (math.cos(theta0 + dtheta) - math.cos(theta0))
        theta = math.atan2(math.sin(theta0 + dtheta), math.cos(theta0 + dtheta))
        self.assertAlmostEqual(final.position.x, x, delta=1e-4)
        self.assertAlmostEqual(final.position.y, y, delta=1e-4)
        self.assertAlmostEqual(math.remainder(yaw_of(final.orientation) - theta, 2 * math.pi), 0.0,
                               delta=1e-4)
        # While turning steadily the true speed is the wheels' v = r (10 + 5) / 2 = 0.375 m/s,
        # not bursts between messages. The median: a late message on a loaded machine moves
        # one period's share into the next, which single samples show.
        expected_v = r * (RIGHT_STEP + LEFT_STEP) / 0.02 / 2.0
        median = sorted(speeds)[len(speeds) // 2]
        self.assertAlmostEqual(median, expected_v, delta=0.2 * expected_v, msg=f"speeds {speeds}")
        self.assertEqual(wheel_states, [], "the simulator published /wheel_states in mode wheels")


if __name__ == "__main__":
    rostest.rosrun("diff_drive_nav", "simulator_wheels", SimulatorWheels)
