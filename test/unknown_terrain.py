#!/usr/bin/env python3
"""Rostest of a goal through unknown terrain: sim.launch localization:=mapping, no
map given to the navigation; the goal lies beyond what the laser sees from the start (off the
localizer's first map), and the way to it crosses an obstacle the start cannot see (the crate
in the south-east room, hidden behind the wall of the door). The planner plans on the growing
map with unknown cells admissible; a map update that blocks the rest of the trajectory makes
the move_base server replan while the robot drives on.

Asserted: the goal is reached within the controller's tolerances plus the localisation's error
bound, without collision; the server planned more than once for it, and none of its plans came
from the obstacle stop (the controller's obstacle state never "blocked"): the replans are the
map updates'; where the new path allows it, i.e. where the trajectory generator hands the
replacing trajectory over from the moving reference (the trajectory that follows the replan
starts at speed), the robot does not stop (its true speed stays above UNDER_WAY_SPEED around the
replan). A replacing trajectory that only brakes the moving reference to rest along the
trajectory in force, followed by one from rest where it stops, is the generator's verdict that
the new plan cannot be handed over (it turns back, or no trajectory from the moving reference
stays in free space): the robot brakes by design; such replans are counted and logged, not
asserted. Every wait is bounded.
"""
import math
import threading
import unittest

import rospy
import rostest
from nav_msgs.msg import Odometry, Path
from std_msgs.msg import String

from diff_drive_nav.msg import Trajectory

from diff_drive_nav.mission import Mission

WORST_POSITION = 0.05  # the localizer's error bound [m]
WORST_HEADING = math.radians(1.0)
# Around a replan (from its /plan to HANDOVER_WINDOW after it) the robot drives on [m/s, s].
UNDER_WAY_SPEED = 0.05
HANDOVER_WINDOW = 1.0
# A trajectory starting at this speed or more was handed over from the moving reference (the
# generator's kMinHandoverSpeed) [m/s]. The one that follows a replan is the first stamped from
# TRAJECTORY_SLACK before the plan's stamp (two nodes' clocks may differ by a few /clock
# messages under load) to TRAJECTORY_WAIT after it [s].
HANDED_OVER_SPEED = 0.05
TRAJECTORY_SLACK = 0.5
TRAJECTORY_WAIT = 5.0


class Recorder:
    """/plan stamps, the true speed history and the controller's obstacle states."""

    def __init__(self):
        self.lock = threading.Lock()
        self.plans = []  # ROS time of each non-empty /plan
        self.speeds = []  # (ROS time, true forward speed)
        self.obstacle_states = []
        # (stamp, start speed, start_time, end time) of each non-empty /trajectory
        self.trajectories = []
        rospy.Subscriber("/plan", Path, self._on_plan)
        rospy.Subscriber("/trajectory", Trajectory, self._on_trajectory)
        rospy.Subscriber("/simulator/ground_truth", Odometry, self._on_truth)
        rospy.Subscriber("/controller/obstacle_state", String, self._on_obstacle_state)

    def _on_plan(self, msg):
        if msg.poses:
            with self.lock:
                self.plans.append(msg.header.stamp.to_sec())

    def _on_trajectory(self, msg):
        if msg.knot_times:
            # Segment 0's linear coefficients: the velocity at its start.
            speed = math.hypot(msg.x_coefficients[2], msg.y_coefficients[2])
            start = msg.start_time.to_sec()
            with self.lock:
                self.trajectories.append((msg.header.stamp.to_sec(), speed, start,
                                          start + msg.knot_times[-1]))

    def handed_over(self, plan_time):
        """Start speed of the first trajectory after the plan at plan_time (None: none came),
        and whether it only brakes: a trajectory from rest starts where it ends."""
        with self.lock:
            after = sorted(entry for entry in self.trajectories
                           if plan_time - TRAJECTORY_SLACK <= entry[0]
                           <= plan_time + TRAJECTORY_WAIT)
        if not after:
            return None, False
        _, speed, _, end = after[0]
        brakes = any(v < HANDED_OVER_SPEED and abs(start - end) <= TRAJECTORY_SLACK
                     for _, v, start, _ in after[1:])
        return speed, brakes

    def _on_truth(self, msg):
        with self.lock:
            self.speeds.append((msg.header.stamp.to_sec(), abs(msg.twist.twist.linear.x)))

    def _on_obstacle_state(self, msg):
        with self.lock:
            self.obstacle_states.append(msg.data)

    def min_speed(self, begin, end):
        with self.lock:
            window = [v for t, v in self.speeds if begin <= t <= end]
        return min(window) if window else float("nan")


class UnknownTerrain(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("unknown_terrain_test")
        cls.mission = Mission(
            max_linear_speed=rospy.get_param("max_linear_speed", 0.5),
            xy_tolerance=rospy.get_param("/controller/xy_tolerance", 0.02) + WORST_POSITION,
            yaw_tolerance=rospy.get_param("/controller/yaw_tolerance", 0.03) + WORST_HEADING)
        cls.recorder = Recorder()
        assert cls.mission.wait_until_ready(), "no ground truth or planner map within 60 s"

    def test_goal_behind_an_unseen_obstacle(self):
        self.assertTrue(rospy.get_param("/prm_planner/allow_unknown"),
                        "mapping mode must let the planner cross unknown cells")
        goal = rospy.get_param("~goal")
        sent = rospy.get_rostime().to_sec()
        result = self.mission.go_to(*goal)
        rospy.loginfo(result.summary())
        self.assertTrue(result.reached, result.summary())
        self.assertEqual(self.mission.collisions, 0, "the simulator reported a collision")
        with self.recorder.lock:
            plans = [t for t in self.recorder.plans if t >= sent]
            states = list(self.recorder.obstacle_states)
        rospy.loginfo(f"{len(plans)} plans for the goal at {[round(t - sent, 1) for t in plans]} s;"
                      f" obstacle states {states}")
        self.assertNotIn("blocked", states, "the obstacle stop replanned, not the map update")
        self.assertGreaterEqual(len(plans), 2, "no replan: the unseen crate never blocked the way")
        braked = 0
        for t in plans[1:]:
            speed = self.recorder.min_speed(t, t + HANDOVER_WINDOW)
            start_speed, brakes = self.recorder.handed_over(t)
            rospy.loginfo(f"replan at {t - sent:.1f} s: true speed >= {speed:.3f} m/s over the "
                          f"next {HANDOVER_WINDOW} s; its trajectory starts at "
                          f"{start_speed if start_speed is not None else float('nan'):.3f} m/s"
                          f"{', brakes along the one in force' if brakes else ''}")
            self.assertIsNotNone(start_speed, f"no trajectory followed the replan at "
                                              f"{t - sent:.1f} s")
            if start_speed < HANDED_OVER_SPEED or brakes:
                braked += 1  # not handed over: braking is the design
                continue
            self.assertGreater(speed, UNDER_WAY_SPEED,
                               f"the robot stopped at the replan {t - sent:.1f} s after the goal, "
                               "although its trajectory was handed over")
        rospy.loginfo(f"{len(plans) - 1 - braked} replans handed over, {braked} braked")


if __name__ == "__main__":
    rostest.rosrun("diff_drive_nav", "unknown_terrain", UnknownTerrain)
