#!/usr/bin/env python3
"""Rostest of sim.launch localization:=localize, through the real topics.

The localizer starts with an initial pose error (the .test file gives it 0.3 m and 15 deg off
the truth), must find the true pose, keep it along the goals within the required bounds (worst
5 cm, heading 1 deg), and the goals must be reached. Then unplanned boxes walled around the
robot hide the map from the laser: the localizer must report "lost", map -> odom must go stale,
the controller must stop on the stale pose ("no_pose"); with the boxes gone it must find the
pose again and the robot reach its goal. Every wait is bounded.
"""
import math
import unittest

import rospy
import rostest
from tf2_msgs.msg import TFMessage
from visualization_msgs.msg import Marker, MarkerArray

from diff_drive_nav.localization_watch import LocalizationWatch
from diff_drive_nav.rostest_fixture import (assert_localised_within, box_marker, drive_to_goals,
                                            localisation_mission, wait_until)
from diff_drive_nav.msg import ControllerState

# Required: localisation error worst < 5 cm, heading < 1 deg.
WORST_POSITION = 0.05
WORST_HEADING = math.radians(1.0)
# Timeouts [s of ROS time].
LOCALISED_TIMEOUT = 30.0
LOST_TIMEOUT = 10.0
# The boxes that hide the map: a square ring this far from the robot's centre [m].
RING = 0.5


def ring_markers(x, y, action):
    sides = [(RING, 0.0, 0.1, 2 * RING + 0.1), (-RING, 0.0, 0.1, 2 * RING + 0.1),
             (0.0, RING, 2 * RING + 0.1, 0.1), (0.0, -RING, 2 * RING + 0.1, 0.1)]
    return MarkerArray(markers=[box_marker(f"hide_{i}", x + dx, y + dy, length, width, 0.5,
                                           action=action)
                                for i, (dx, dy, length, width) in enumerate(sides)])


class LocalizeMode(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("localization_localize_test")
        cls.mission = localisation_mission(WORST_POSITION, WORST_HEADING)
        cls.watch = LocalizationWatch()
        cls.controller_phase = None
        rospy.Subscriber("/controller/state", ControllerState,
                         lambda msg: setattr(cls, "controller_phase", msg.phase))
        cls.obstacles = rospy.Publisher("/simulator/obstacle_updates", MarkerArray, queue_size=1,
                                        latch=True)
        cls.map_to_odom_stamp = None
        rospy.Subscriber("/tf", TFMessage, cls.on_tf)
        assert cls.mission.wait_until_ready(), "no ground truth or planner map within 60 s"

    def test_1_finds_the_pose_from_an_initial_error_and_keeps_it_to_the_goals(self):
        self.assertTrue(self.watch.wait_for_state("tracking", LOCALISED_TIMEOUT),
                        f"not localised within {LOCALISED_TIMEOUT} s: state "
                        f"{self.watch.state_name()}")
        self.watch.start()
        drive_to_goals(self, self.mission, rospy.get_param("~goals"))
        rospy.loginfo(self.watch.odometry.summary("odometry"))
        assert_localised_within(self, self.watch.localizer, WORST_POSITION, WORST_HEADING)
        self.assertNotIn("lost", self.watch.states_seen)

    @classmethod
    def on_tf(cls, msg):
        for transform in msg.transforms:
            if transform.header.frame_id == "map" and transform.child_frame_id == "odom":
                cls.map_to_odom_stamp = transform.header.stamp

    def map_to_odom_age(self):
        """Age of the newest map -> odom on /tf [s of ROS time]."""
        return (rospy.get_rostime() - self.map_to_odom_stamp).to_sec()

    def test_2_hidden_map_is_lost_and_stops_the_robot_then_found_again(self):
        self.assertTrue(self.watch.wait_for_state("tracking", LOCALISED_TIMEOUT))
        x, y, _ = self.mission.pose()
        self.obstacles.publish(ring_markers(x, y, Marker.ADD))
        self.assertTrue(self.watch.wait_for_state("lost", LOST_TIMEOUT),
                        f"not lost within {LOST_TIMEOUT} s with the map hidden: state "
                        f"{self.watch.state_name()}")
        # No fresh map -> odom: it ages past the controller's pose_timeout, and a goal now
        # finds the controller without a pose.
        pose_timeout = rospy.get_param("/controller/pose_timeout", 0.5)
        wait_until(lambda: self.map_to_odom_age() > pose_timeout + 0.2, LOST_TIMEOUT, period=0.1)
        self.assertGreater(self.map_to_odom_age(), pose_timeout)
        goal = rospy.get_param("~goal_after_lost")
        self.mission.send_goal(*goal)
        wait_until(lambda: self.controller_phase == "no_pose", LOST_TIMEOUT)
        self.assertEqual(self.controller_phase, "no_pose")
        self.assertTrue(self.mission.stays_still(2.0), "the robot moved while lost")
        # The boxes go: the search around the dead-reckoned pose finds it again.
        self.obstacles.publish(ring_markers(x, y, Marker.DELETE))
        self.assertTrue(self.watch.wait_for_state("tracking", LOCALISED_TIMEOUT),
                        f"not found again: state {self.watch.state_name()}")
        self.watch.start()
        result = self.mission.go_to(*goal)
        self.assertTrue(result.reached, result.summary())
        self.assertLess(self.watch.localizer.worst(), WORST_POSITION,
                        self.watch.localizer.summary("localizer"))


if __name__ == "__main__":
    rostest.rosrun("diff_drive_nav", "localization_localize", LocalizeMode)
