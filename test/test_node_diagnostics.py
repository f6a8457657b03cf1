#!/usr/bin/env python3
"""rostest: the controller's and the planner's /diagnostics (test/diagnostics_nodes.test) say
what happens, with the reason, and diagnostics_status prints them:

- the planner with its map: OK "ready"; a plan to a goal in a wall: WARN naming the reason
  ~plan_path gave; a plan that exists: OK with its length;
- the controller without any tf: WARN (a task would be held); given a goal: ERROR "no pose ...
  robot held" naming the goal; diagnostics_status exits 2 and prints it.
Every wait is bounded.
"""
import subprocess
import threading
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from geometry_msgs.msg import PoseStamped

from diff_drive_nav.srv import PlanPath, PlanPathRequest

PLANNER = "prm_planner: roadmap and queries"
CONTROLLER = "controller: pose, obstacles and task"
WAIT = 20.0  # bound of every wait [s]


def pose(x, y):
    msg = PoseStamped()
    msg.header.frame_id = "map"
    msg.pose.position.x = x
    msg.pose.position.y = y
    msg.pose.orientation.w = 1.0
    return msg


class NodeDiagnostics(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_node_diagnostics")
        cls.lock = threading.Condition()
        cls.statuses = {}
        rospy.Subscriber("/diagnostics", DiagnosticArray, cls.on_diagnostics)

    @classmethod
    def on_diagnostics(cls, msg):
        with cls.lock:
            for status in msg.status:
                cls.statuses[status.name] = status
            cls.lock.notify_all()

    def wait_for(self, name, level, texts):
        """Waits for a status of name at level whose message contains every text."""
        deadline = rospy.get_time() + WAIT
        with self.lock:
            self.statuses.pop(name, None)  # a fresh one
            while not rospy.is_shutdown():
                status = self.statuses.get(name)
                if status and status.level == level and all(t in status.message for t in texts):
                    return status
                left = deadline - rospy.get_time()
                if left <= 0.0:
                    break
                self.lock.wait(min(left, 0.5))
        self.fail(f"no {name} at level {level} with {texts} within {WAIT} s; last: "
                  f"{status.level if status else None} {status.message if status else None!r}")

    def test_planner(self):
        status = self.wait_for(PLANNER, DiagnosticStatus.OK, ["ready"])
        values = {v.key: v.value for v in status.values}
        self.assertGreater(int(values["roadmap nodes"]), 0, values)
        self.assertGreater(int(values["roadmap edges"]), 0, values)
        rospy.wait_for_service("prm_planner/plan_path", WAIT)
        plan_path = rospy.ServiceProxy("prm_planner/plan_path", PlanPath)
        wall = pose(rospy.get_param("~wall_x"), rospy.get_param("~wall_y"))
        response = plan_path(PlanPathRequest(start=pose(1.0, 1.0), goal=wall))
        self.assertFalse(response.success)
        self.assertTrue(response.reason)
        self.wait_for(PLANNER, DiagnosticStatus.WARN, ["last query failed", response.reason])
        response = plan_path(PlanPathRequest(start=pose(1.0, 1.0), goal=pose(8.5, 6.5)))
        self.assertTrue(response.success, response.reason)
        status = self.wait_for(PLANNER, DiagnosticStatus.OK, ["ready, last plan"])
        length = float({v.key: v.value for v in status.values}["last plan length [m]"])
        self.assertGreater(length, 7.5)  # at least the straight line from (1, 1) to (8.5, 6.5)

    def test_controller(self):
        self.wait_for(CONTROLLER, DiagnosticStatus.WARN, ["no pose", "a task would be held", "idle"])
        goal_pub = rospy.Publisher("controller/goal", PoseStamped, queue_size=1, latch=True)
        goal_pub.publish(pose(2.0, 1.5))
        status = self.wait_for(CONTROLLER, DiagnosticStatus.ERROR,
                               ["no pose", "robot held", "(2.00, 1.50, 0.00)"])
        values = {v.key: v.value for v in status.values}
        self.assertEqual(values["task"], "running")
        tool = subprocess.run(["rosrun", "diff_drive_nav", "diagnostics_status", "--wait", "2.5"],
                              capture_output=True, text=True, timeout=30)
        self.assertEqual(tool.returncode, 2, tool.stdout + tool.stderr)
        self.assertIn(f"ERROR  {CONTROLLER}: no pose", tool.stdout)
        self.assertIn(f"{PLANNER}:", tool.stdout)


if __name__ == "__main__":
    rostest.rosrun("diff_drive_nav", "test_node_diagnostics", NodeDiagnostics)
