#!/usr/bin/env python3
"""rostest: motor_driver's serial backend (robot.launch) against test/fake_motor_board.py over a
socat pty pair. cmd_vel must drive the fake wheels through the real serial code and show on
/odom; garbage on the line, a silent board and a pulled link must be survived as
docs/serial_protocol.md specifies. Every wait is bounded.
"""
import math
import threading
import time
import unittest

import rospy
import rostest
from nav_msgs.msg import Odometry
from sensor_msgs.msg import JointState
from std_msgs.msg import Bool, String, UInt32

from diff_drive_nav.msg import WheelCmd
from diff_drive_nav.rostest_fixture import TwistStream, wait_until

WHEEL_RADIUS = 0.05     # config/robot.yaml
ENCODER_TIMEOUT = 0.25  # config/motor_driver.yaml
RECONNECT_PERIOD = 1.0  # config/motor_driver.yaml
SPEED = 0.2             # commanded v [m/s]
SPEED_BOUND = 1.5 * SPEED  # faster than the robot drives at SPEED, PI overshoot included [m/s]
WAIT = 20.0             # bound of every wait [s]


class SerialBackend(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_serial_backend")
        cls.lock = threading.Lock()
        cls.odom = None
        cls.odom_times = []
        cls.odom_positions = []  # (stamp, x, y) of every /odom message
        cls.wheels = None
        cls.command = None
        cls.command_stamps = []
        cls.expired = 0
        cls.link_up = False
        cls.fault_pub = rospy.Publisher("fake_motor_board/fault", String, queue_size=10)
        rospy.Subscriber("odom", Odometry, cls.on_odom)
        rospy.Subscriber("fake_motor_board/wheels", JointState, cls.on_wheels)
        rospy.Subscriber("fake_motor_board/command", WheelCmd, cls.on_command)
        rospy.Subscriber("fake_motor_board/link_up", Bool, cls.on_link)
        rospy.Subscriber("fake_motor_board/expired", UInt32, cls.on_expired)
        # cmd_vel at 20 Hz (zero at first) from a thread, so the tests only set what is commanded.
        cls.cmd_vel = TwistStream(v=0.0)
        assert cls.wait_for(lambda: cls.odom is not None and cls.wheels is not None), \
            "no /odom or fake board within %g s" % WAIT
        # The publisher may still be connecting: wait until the fault topic has a subscriber.
        assert cls.wait_for(lambda: cls.fault_pub.get_num_connections() > 0)

    @classmethod
    def tearDownClass(cls):
        cls.cmd_vel.stop()

    @classmethod
    def on_odom(cls, msg):
        with cls.lock:
            cls.odom = msg
            cls.odom_times.append(msg.header.stamp.to_sec())
            cls.odom_positions.append((msg.header.stamp.to_sec(), msg.pose.pose.position.x,
                                       msg.pose.pose.position.y))

    @classmethod
    def on_wheels(cls, msg):
        with cls.lock:
            cls.wheels = msg

    @classmethod
    def on_command(cls, msg):
        with cls.lock:
            cls.command = msg
            cls.command_stamps.append(msg.header.stamp.to_sec())

    @classmethod
    def on_expired(cls, msg):
        with cls.lock:
            cls.expired = msg.data

    @classmethod
    def on_link(cls, msg):
        with cls.lock:
            cls.link_up = msg.data

    @classmethod
    def wait_for(cls, condition, timeout=WAIT):
        return wait_until(condition, timeout, cls.lock, period=0.01, wall_clock=True)

    def command_speed(self, v, omega=0.0):
        self.cmd_vel.command(v, omega)

    def wheel_speeds(self):
        return self.wheels.velocity  # left, right

    def odom_speed(self):
        return self.odom.twist.twist.linear.x

    def at_speed(self, v, tolerance=0.05):
        wheel = v / WHEEL_RADIUS
        return (self.wheels is not None and self.odom is not None
                and all(abs(w - wheel) < tolerance * abs(wheel) for w in self.wheel_speeds())
                and abs(self.odom_speed() - v) < tolerance * abs(v))

    def stopped(self):
        return self.wheels is not None and all(abs(w) < 0.05 for w in self.wheel_speeds())

    def test_1_cmd_vel_drives_the_wheels_and_odom_shows_it(self):
        with self.lock:
            start_odom = self.odom.pose.pose.position.x
            start_wheels = sum(self.wheels.position) / 2.0
        self.command_speed(SPEED)
        self.assertTrue(self.wait_for(lambda: self.at_speed(SPEED)),
                        "wheels %s, odom v %s" % (self.wheel_speeds(), self.odom_speed()))
        # A stretch of the board's own wheels to compare with (0.25 m: over a second at speed).
        self.assertTrue(self.wait_for(
            lambda: WHEEL_RADIUS * (sum(self.wheels.position) / 2.0 - start_wheels) > 0.25))
        self.command_speed(0.0)
        # At rest, and the odometry has seen it (its speed is zero): its pose is the final one.
        self.assertTrue(self.wait_for(lambda: self.stopped() and abs(self.odom_speed()) < 1e-3),
                        "wheels %s, odom v %s" % (self.wheel_speeds(), self.odom_speed()))
        with self.lock:
            travel_odom = self.odom.pose.pose.position.x - start_odom
            travel_wheels = WHEEL_RADIUS * (sum(self.wheels.position) / 2.0 - start_wheels)
        self.assertGreater(travel_wheels, 0.2)
        # Quantisation: one tick (2 pi / 4096 rad) on a 5 cm wheel is 77 um.
        self.assertAlmostEqual(travel_odom, travel_wheels, delta=0.005)

    def test_2_garbage_on_the_line_is_survived(self):
        self.command_speed(SPEED)
        self.assertTrue(self.wait_for(lambda: self.at_speed(SPEED)))
        with self.lock:
            SerialBackend.odom_times = []
        for _ in range(10):
            self.fault_pub.publish(String("garbage"))
            time.sleep(0.1)  # the pace of the bursts, not a wait
        # Half a second of odometry after the last burst (at its 100 Hz): the driver's stamps,
        # which its own scheduling sets, not when this test happens to receive them.
        with self.lock:
            after_bursts = len(self.odom_times)
        self.assertTrue(self.wait_for(lambda: len(self.odom_times) >= after_bursts + 50),
                        "odometry stopped")
        with self.lock:
            times = list(self.odom_times)
            running = self.at_speed(SPEED)
        gaps = [b - a for a, b in zip(times, times[1:])]
        self.assertLess(max(gaps), ENCODER_TIMEOUT, "an encoder timeout during the garbage")
        self.assertTrue(running, "the wheels lost their speed")

    def test_3_silent_board_stops_the_motors_and_recovers(self):
        self.command_speed(SPEED)
        self.assertTrue(self.wait_for(lambda: self.at_speed(SPEED)))
        self.fault_pub.publish(String("silence 1.5"))
        # No encoder data for encoder_timeout: the driver commands 0 V ...
        self.assertTrue(self.wait_for(
            lambda: self.command.right == 0.0 and self.command.left == 0.0, timeout=1.0),
            "still commanding %s" % self.command)
        self.assertTrue(self.wait_for(self.stopped, timeout=3.0))
        # ... and resumes when the data returns, with cmd_vel still streaming.
        self.assertTrue(self.wait_for(lambda: self.at_speed(SPEED), timeout=5.0))

    def test_4_pulled_link_is_reconnected(self):
        self.command_speed(SPEED)
        self.assertTrue(self.wait_for(lambda: self.at_speed(SPEED)))
        self.fault_pub.publish(String("unplug"))
        self.assertTrue(self.wait_for(lambda: not self.link_up, timeout=5.0))
        # The board's own watchdog stops the wheels: no commands reach it.
        self.assertTrue(self.wait_for(self.stopped, timeout=3.0))
        time.sleep(0.5)
        self.fault_pub.publish(String("replug"))
        self.assertTrue(self.wait_for(lambda: self.link_up, timeout=5.0))
        self.assertTrue(self.wait_for(lambda: self.at_speed(SPEED),
                                      timeout=RECONNECT_PERIOD + 5.0),
                        "no reconnection: wheels %s" % (self.wheel_speeds(),))

    def watch_during_fault(self, fault, messages):
        """Largest |voltage| the board was given and largest odometry jump while `fault` acts,
        over the next `messages` odometry messages. A jump: how far the pose moved between two
        consecutive messages of the driver beyond what the wheels at SPEED_BOUND cover in the
        time between their stamps, so that neither this test's scheduling on a loaded machine
        (a late look spans several messages) nor the board's or the driver's (a late encoder
        frame holds more motion) counts as one. The voltage is the board's last command as this
        test looks at it (every 10 ms): every command counted would also count the PI's answer
        to a fake board that Python's scheduling held up for a few tenths of a second (10 V
        once at load 21), which is not the fault's doing."""
        largest_voltage = [0.0]

        def enough_messages():
            command = self.command
            largest_voltage[0] = max(largest_voltage[0], abs(command.right), abs(command.left))
            return len(self.odom_positions) >= first_odom + messages

        with self.lock:
            first_odom = len(self.odom_positions)
        self.fault_pub.publish(String(fault))
        self.assertTrue(self.wait_for(enough_messages), "%s: the odometry stopped" % fault)
        with self.lock:
            track = self.odom_positions[max(0, first_odom - 1):]
        largest_step = max(math.hypot(b[1] - a[1], b[2] - a[2]) - SPEED_BOUND * abs(b[0] - a[0])
                           for a, b in zip(track, track[1:]))
        return largest_voltage[0], largest_step

    def test_6_implausible_encoder_frames_are_refused(self):
        # One checksummed ENC frame with +1e9 ticks drove both motors at +-12 V and
        # made the odometry jump 76.7 km; a board clock going back with it did the same.
        self.command_speed(SPEED)
        self.assertTrue(self.wait_for(lambda: self.at_speed(SPEED)))
        with self.lock:
            steady = max(abs(self.command.right), abs(self.command.left))
        for fault in ("jump", "clockback"):
            voltage, step = self.watch_during_fault(fault, 100)  # a second at 100 Hz
            # At 0.2 m/s a wheel needs ~2.7 V; 1 cm beyond the motion: 76.7 km was the bug.
            self.assertLess(voltage, steady + 2.0, "%s: the motors were driven hard" % fault)
            self.assertLess(step, 0.01, "%s: the odometry jumped %.3f m" % (fault, step))
            self.assertTrue(self.wait_for(lambda: self.at_speed(SPEED), timeout=2.0), fault)

    def test_7_commands_held_up_in_the_link_are_dropped_by_the_board(self):
        # After the board stopped reading for 3 s, 320 stale CMD frames reached it
        # in 0.2 s. Each CMD carries its expiry in board time now: the board drops them.
        # Measured on the board's stamps of the commands it applied (not on their arrival here,
        # which a loaded machine delays and smears).
        self.command_speed(SPEED)
        self.assertTrue(self.wait_for(lambda: self.at_speed(SPEED)))
        with self.lock:
            # Starts with the time of the fault: the deaf spell may begin before any command.
            SerialBackend.command_stamps = [rospy.get_time()]
            expired_before = self.expired
        stamps = SerialBackend.command_stamps
        self.fault_pub.publish(String("deaf 3.0"))

        def first_after_gap():
            return next((stamps[i] for i in range(1, len(stamps))
                         if stamps[i] - stamps[i - 1] > 1.0), None)
        # The board goes deaf (no command applied for > 1 s), then reads again.
        self.assertTrue(self.wait_for(lambda: first_after_gap() is not None, timeout=15.0),
                        "no deaf spell in the %d commands the board applied" % len(stamps))
        resumed = first_after_gap()
        self.assertTrue(self.wait_for(lambda: stamps[-1] > resumed + 0.2, timeout=5.0))
        # The ~300 commands sent while the board was deaf (100 Hz for 3 s) are recognised as
        # stale by their expiry: all but those of the last 0.1 s (their lifetime) are dropped
        # (~290; at least 200 even if the driver fell behind its rate).
        self.assertTrue(self.wait_for(lambda: self.expired - expired_before >= 200, timeout=5.0),
                        "only %d stale commands dropped" % (self.expired - expired_before))
        burst = sum(1 for t in stamps if resumed <= t <= resumed + 0.2)
        # Applied in the 0.2 s after: the fresh ones (20 at 100 Hz) and the last 0.1 s of the
        # queue, give or take the board's own scheduling on a loaded machine; not a burst of the
        # queue (156 applied in 0.2 s with the board's expiry check disabled).
        self.assertLess(burst, 60, "%d commands applied within 0.2 s after the board read "
                        "again" % burst)
        self.assertTrue(self.wait_for(lambda: self.at_speed(SPEED), timeout=5.0))

    def test_5_stream_stopping_stops_the_wheels(self):
        self.command_speed(SPEED)
        self.assertTrue(self.wait_for(lambda: self.at_speed(SPEED)))
        self.cmd_vel.command(None)  # silence, no zero command
        self.assertTrue(self.wait_for(self.stopped, timeout=0.5 + 1.0))
        self.cmd_vel.command(0.0)


if __name__ == "__main__":
    rostest.rosrun("diff_drive_nav", "serial_backend", SerialBackend)
