#!/usr/bin/env python3
"""A motor-controller board for the serial backend's rostest, on the far end of a socat
pseudo-terminal pair (docs/serial_protocol.md).

It starts socat itself: one pty linked at ~driver_port (what motor_driver opens), the other at
~board_port (its own end). The wheels are the simulator's DC motor model (tau w' = K u - w,
|u| <= max_voltage, integrated exactly), the encoders count ticks_per_revolution per turn.
It answers the protocol: CMD in (with the board's 0.25 s command watchdog), ENC at 100 Hz and
HB at 10 Hz out.

Topics:
  ~wheels  (sensor_msgs/JointState)  true wheel angles [rad] and speeds [rad/s], 50 Hz
  ~command (diff_drive_nav/WheelCmd) the last CMD received, stamped on arrival
  ~link_up (std_msgs/Bool, latched)  whether the pty pair exists
  ~expired (std_msgs/UInt32, latched) CMD frames dropped unapplied as expired, in all
  ~fault   (std_msgs/String, in)     "garbage": a burst of every kind of bad line;
                                     "silence <s>": no ENC/HB for <s> seconds (link stays);
                                     "unplug": socat ends, the link disappears;
                                     "replug": socat comes back on the same paths;
                                     "jump": one well-formed ENC frame with +1e9 ticks;
                                     "clockback": one ENC frame 5 s back in board time, with
                                     +1e9 ticks;
                                     "deaf <s>": CMD frames are not read for <s> seconds (they
                                     queue up in the link; ENC/HB go on)
A CMD whose expiry field (board time) has passed when it is read is dropped unapplied and not
published on ~command.
"""
import math
import os
import random
import subprocess
import threading
import time
from functools import reduce

import rospy
import serial
from sensor_msgs.msg import JointState
from std_msgs.msg import Bool, String, UInt32

from diff_drive_nav.msg import WheelCmd

PHYSICS_PERIOD = 0.0025   # [s]
ENCODER_PERIOD = 0.01     # ENC frames [s]
HEARTBEAT_PERIOD = 0.1    # HB frames [s]
WHEELS_PERIOD = 0.02      # ~wheels topic [s]
COMMAND_WATCHDOG = 0.25   # no CMD for this long -> 0 V [s]
LINK_WAIT = 5.0           # bound on waiting for socat's links [s]


def checksum(payload):
    return reduce(lambda total, char: total ^ ord(char), payload, 0)


def frame(payload):
    return "$%s*%02X\n" % (payload, checksum(payload))


def parse_command(line):
    """(seq, right, left) of a valid CMD line, else None."""
    line = line.strip()
    if len(line) < 5 or line[0] != "$" or line[-3] != "*":
        return None
    payload = line[1:-3]
    try:
        if int(line[-2:], 16) != checksum(payload):
            return None
        fields = payload.split(",")
        if fields[0] != "CMD" or len(fields) not in (4, 5):
            return None
        values = int(fields[1]), float(fields[2]), float(fields[3])
        expires_us = int(fields[4]) if len(fields) == 5 else 0
    except ValueError:
        return None
    return values + (expires_us,) if all(math.isfinite(v) for v in values[1:]) else None


class Motor:
    def __init__(self, gain, time_constant, max_voltage):
        self.gain, self.tau, self.max_voltage = gain, time_constant, max_voltage
        self.speed = 0.0
        self.angle = 0.0

    def step(self, voltage, dt):
        steady = self.gain * max(-self.max_voltage, min(self.max_voltage, voltage))
        settled = -math.expm1(-dt / self.tau)
        transient = self.speed - steady
        self.angle += steady * dt + transient * self.tau * settled
        self.speed = steady + transient * (1.0 - settled)


class FakeBoard:
    def __init__(self):
        self.driver_port = rospy.get_param("~driver_port")
        self.board_port = rospy.get_param("~board_port")
        gain = rospy.get_param("~motor_gain", 1.5)
        tau = rospy.get_param("~motor_time_constant", 0.1)
        max_voltage = rospy.get_param("~max_voltage", 12.0)
        self.ticks_per_radian = rospy.get_param("~ticks_per_revolution", 4096) / (2.0 * math.pi)
        self.right, self.left = Motor(gain, tau, max_voltage), Motor(gain, tau, max_voltage)
        self.voltages = (0.0, 0.0)
        self.last_command = None
        self.silent_until = 0.0
        self.deaf_until = 0.0
        self.expired = 0
        self.start = time.monotonic()
        self.lock = threading.Lock()
        self.socat = None
        self.port = None
        self.pending_faults = []
        self.wheels_pub = rospy.Publisher("~wheels", JointState, queue_size=10)
        self.command_pub = rospy.Publisher("~command", WheelCmd, queue_size=10)
        self.link_pub = rospy.Publisher("~link_up", Bool, queue_size=1, latch=True)
        self.expired_pub = rospy.Publisher("~expired", UInt32, queue_size=1, latch=True)
        self.expired_total = 0
        rospy.Subscriber("~fault", String, self.on_fault)
        self.plug()

    def plug(self):
        os.makedirs(os.path.dirname(self.driver_port), exist_ok=True)
        os.makedirs(os.path.dirname(self.board_port), exist_ok=True)
        self.socat = subprocess.Popen(
            ["socat", "-d", "-d", "pty,raw,echo=0,link=" + self.driver_port,
             "pty,raw,echo=0,link=" + self.board_port],
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        deadline = time.monotonic() + LINK_WAIT
        while not (os.path.exists(self.driver_port) and os.path.exists(self.board_port)):
            if time.monotonic() > deadline or self.socat.poll() is not None:
                raise RuntimeError("socat did not make the pty pair")
            time.sleep(0.01)
        self.port = serial.Serial(self.board_port, 115200, timeout=0)
        self.link_pub.publish(Bool(True))
        rospy.loginfo("fake board: link up, driver side %s", self.driver_port)

    def unplug(self):
        if self.port is not None:
            self.port.close()
            self.port = None
        if self.socat is not None:
            self.socat.terminate()
            self.socat.wait(timeout=5.0)
            self.socat = None
        self.link_pub.publish(Bool(False))
        rospy.loginfo("fake board: link pulled")

    def on_fault(self, msg):
        with self.lock:
            self.pending_faults.append(msg.data)

    def apply_fault(self, fault, now):
        if fault == "garbage":
            good = frame("ENC,%d,0,0" % int((now - self.start) * 1e6))
            burst = (bytes(random.getrandbits(8) for _ in range(200)) + b"\n"
                     + ("$ENC,1,2,3*%02X\n" % (checksum("ENC,1,2,3") ^ 0x5A)).encode()  # checksum
                     + good[: len(good) // 2].encode() + b"\n"                   # truncated
                     + b"Z" * 300 + b"\n"                                        # over-long
                     + frame("ENC,1,2").encode()                                 # wrong fields
                     + b"noise$HB" + b"\n")                                      # stray bytes
            self.write(burst)
        elif fault in ("jump", "clockback"):
            back = 5.0 if fault == "clockback" else 0.0
            self.write(frame("ENC,%d,%d,%d" % (
                max(0, int((now - self.start - back) * 1e6)),
                math.floor(self.right.angle * self.ticks_per_radian) + 10**9,
                math.floor(self.left.angle * self.ticks_per_radian) + 10**9)))
        elif fault.startswith("deaf"):
            self.deaf_until = now + float(fault.split()[1])
        elif fault.startswith("silence"):
            self.silent_until = now + float(fault.split()[1])
        elif fault == "unplug":
            self.unplug()
        elif fault == "replug":
            self.plug()

    def write(self, data):
        if self.port is None:
            return
        try:
            self.port.write(data if isinstance(data, bytes) else data.encode())
        except (serial.SerialException, OSError):
            pass

    def read_commands(self, now, buffer):
        if self.port is None or now < self.deaf_until:
            return buffer
        try:
            buffer += self.port.read(4096)
        except (serial.SerialException, OSError):
            return b""
        *lines, buffer = buffer.split(b"\n")
        for line in lines:
            parsed = parse_command(line.decode("ascii", "replace"))
            if parsed is None:
                continue
            if parsed[3] and parsed[3] < int((now - self.start) * 1e6):
                self.expired += 1  # stale: waited in the link past its expiry
                continue
            if self.expired:
                rospy.loginfo("fake board: %d expired CMD frames dropped", self.expired)
                self.expired_total += self.expired
                self.expired_pub.publish(UInt32(self.expired_total))
                self.expired = 0
            self.voltages = parsed[1], parsed[2]
            self.last_command = now
            msg = WheelCmd()
            msg.header.stamp = rospy.Time.now()
            msg.right, msg.left = self.voltages
            self.command_pub.publish(msg)
        return buffer

    def run(self):
        buffer = b""
        last = time.monotonic()
        next_encoder = next_heartbeat = next_wheels = last
        while not rospy.is_shutdown():
            time.sleep(PHYSICS_PERIOD)
            now = time.monotonic()
            with self.lock:
                faults, self.pending_faults = self.pending_faults, []
            for fault in faults:
                self.apply_fault(fault, now)
            buffer = self.read_commands(now, buffer)
            watchdog = self.last_command is None or now - self.last_command > COMMAND_WATCHDOG
            voltages = (0.0, 0.0) if watchdog else self.voltages
            self.right.step(voltages[0], now - last)
            self.left.step(voltages[1], now - last)
            last = now
            board_us = int((now - self.start) * 1e6)
            speaking = now >= self.silent_until
            if now >= next_encoder:
                next_encoder += ENCODER_PERIOD
                if speaking:
                    self.write(frame("ENC,%d,%d,%d" % (
                        board_us, math.floor(self.right.angle * self.ticks_per_radian),
                        math.floor(self.left.angle * self.ticks_per_radian))))
            if now >= next_heartbeat:
                next_heartbeat += HEARTBEAT_PERIOD
                if speaking:
                    self.write(frame("HB,%d,%d" % (board_us, 1 if watchdog else 0)))
            if now >= next_wheels:
                next_wheels += WHEELS_PERIOD
                state = JointState()
                state.header.stamp = rospy.Time.now()
                state.name = ["left_wheel_joint", "right_wheel_joint"]
                state.position = [self.left.angle, self.right.angle]
                state.velocity = [self.left.speed, self.right.speed]
                self.wheels_pub.publish(state)
        self.unplug()
        for folder in {os.path.dirname(self.driver_port), os.path.dirname(self.board_port)}:
            try:
                os.rmdir(folder)  # socat has removed its links; leave nothing behind
            except OSError:
                pass


if __name__ == "__main__":
    rospy.init_node("fake_motor_board")
    FakeBoard().run()
