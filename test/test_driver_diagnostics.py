#!/usr/bin/env python3
"""rostest: motor_driver's /diagnostics (test/diagnostics_driver.test) say what happens on the
serial link, with the reason, and diagnostics_status prints it:

- idle after the start: OK "idle"; a slow cmd_vel: OK "driving";
- cmd_vel stops while moving: WARN naming the watchdog;
- the link pulled: ERROR "no encoder data"; diagnostics_status exits 2 and prints the reason;
  plugged back, with zero commands: OK "stopped";
- a command the weak motors cannot follow: WARN naming the voltage limit.
Every wait is bounded.
"""
import subprocess
import threading
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from std_msgs.msg import String

from diff_drive_nav.rostest_fixture import TwistStream, wait_until

NAME = "motor_driver: motors and link"
WAIT = 20.0  # bound of every wait [s]
TOOL_TIMEOUT = 90.0  # bound of the diagnostics_status run [s]


class DriverDiagnostics(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_driver_diagnostics")
        cls.lock = threading.Condition()
        cls.status = None
        cls.cmd_vel = TwistStream()  # nothing until a test commands
        cls.fault_pub = rospy.Publisher("fake_motor_board/fault", String, queue_size=10)
        rospy.Subscriber("/diagnostics", DiagnosticArray, cls.on_diagnostics)

    @classmethod
    def on_diagnostics(cls, msg):
        for status in msg.status:
            if status.name == NAME:
                with cls.lock:
                    cls.status = status
                    cls.lock.notify_all()

    def wait_for(self, level, text):
        """Waits for a status of the level whose message contains text; returns the last one."""
        deadline = rospy.get_time() + WAIT
        with self.lock:
            while not rospy.is_shutdown() and rospy.get_time() < deadline:
                if (self.status is not None and self.status.level == level
                        and text in self.status.message):
                    return self.status
                self.lock.wait(0.1)
            return self.status

    def expect(self, level, text):
        status = self.wait_for(level, text)
        self.assertIsNotNone(status, f"no '{NAME}' on /diagnostics")
        self.assertEqual((status.level, text in status.message), (level, True),
                         f"wanted level {level} with '{text}', got {status.level}: {status.message}")

    def command(self, speed):
        """What the streaming thread sends from now on (None: nothing)."""
        self.cmd_vel.command(speed)

    def test_diagnostics_follow_the_link(self):
        self.expect(DiagnosticStatus.OK, "idle")
        # Each fault is sent once: the fake board must be connected to hear it.
        self.assertTrue(wait_until(lambda: self.fault_pub.get_num_connections() > 0, WAIT),
                        "the fake motor board does not subscribe to its fault topic")
        self.command(0.1)  # 2 rad/s: 4 V on the weak motors
        self.expect(DiagnosticStatus.OK, "driving")
        self.command(None)  # cmd_vel stops while moving
        self.expect(DiagnosticStatus.WARN, "the watchdog stopped the motors")

        self.fault_pub.publish(String("unplug"))
        self.expect(DiagnosticStatus.ERROR, "no encoder data")
        # The timeout only catches a hung tool: on a loaded machine its start (python, rospy,
        # the master) alone took over 30 s once.
        tool = subprocess.run(["rosrun", "diff_drive_nav", "diagnostics_status", "--wait", "2.5"],
                              capture_output=True, text=True, timeout=TOOL_TIMEOUT)
        self.assertEqual(tool.returncode, 2, tool.stdout + tool.stderr)
        self.assertIn(f"ERROR  {NAME}: no encoder data", tool.stdout)
        self.fault_pub.publish(String("replug"))
        self.command(0.0)  # zero commands: no longer the watchdog's stop
        self.expect(DiagnosticStatus.OK, "stopped")

        self.command(0.45)  # 9 rad/s: 18 V, beyond the 12 V supply
        self.expect(DiagnosticStatus.WARN, "voltage limit")
        self.command(0.0)


if __name__ == "__main__":
    rostest.rosrun("diff_drive_nav", "diagnostics_driver", DriverDiagnostics)
