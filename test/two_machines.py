#!/usr/bin/env python3
"""The checks of test/two_machines.sh, run on the "robot" machine (its network namespace), next
to the fake motor board, so that the board stays observable while the link is cut:

  two_machines.py --link-down CMD --link-up CMD

1. A goal sent from here crosses the link to the workstation's planner and is reached (the
   workstation's simulator follows the board's wheels: ~ground_truth is the true pose).
2. A far goal; once the board's wheels turn at speed, CMD --link-down cuts the link. The
   driver's watchdog must stop the motors within cmd_timeout + 0.5 s, measured on the board's
   true wheel speeds (fake_motor_board/wheels, stamped by the board), and they must stay
   stopped while the link is down: the board's true wheel angles turn by less than 1 mm at the
   rim from the stop on (the peak speed is printed, not judged: the brake overshoots through
   zero for a few tens of ms after the first sample below STOPPED_WHEEL_SPEED, with the loop's
   latency over the serial line); the driver's /diagnostics must say why (WARN, watchdog).
3. CMD --link-up restores the link; the next goal must be reached.
Exit status 0 when all of it holds; every wait is bounded. Prints the measured figures.
"""
import argparse
import subprocess
import sys
import threading

import rospy
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from sensor_msgs.msg import JointState
from tf2_msgs.msg import TFMessage

from diff_drive_nav.mission import Mission

MOVING_WHEEL_SPEED = 4.0   # wheels "at speed" before the cut: 0.2 m/s with r = 0.05 m [rad/s]
STOPPED_WHEEL_SPEED = 0.05  # both wheels below this: the motors have stopped [rad/s]
# Stopped means the robot stays put: each wheel's rim travels less than this after the stop [m]
# (a replayed command turns them by radians; a creep at STOPPED_WHEEL_SPEED over HOLD_DOWN, by
# 3.75 mm with r = 0.05 m).
STILL_RIM_TRAVEL = 0.001
STOP_MARGIN = 0.5           # the required bound: cmd_timeout + this [s]
HOLD_DOWN = 1.5             # the link stays down this long after the stop [s]
WAIT = 60.0                 # bound of the waits for the system and for motion [s]


class Board:
    """The fake board's true wheel speeds, as it stamps them."""

    def __init__(self):
        self.lock = threading.Condition()
        # (stamp [s], right [rad/s], left [rad/s], right [rad], left [rad])
        self.samples = []
        rospy.Subscriber("fake_motor_board/wheels", JointState, self.on_wheels)

    def on_wheels(self, msg):
        speeds = dict(zip(msg.name, msg.velocity))
        angles = dict(zip(msg.name, msg.position))
        with self.lock:
            self.samples.append((msg.header.stamp.to_sec(), speeds.get("right_wheel_joint", 0.0),
                                 speeds.get("left_wheel_joint", 0.0),
                                 angles.get("right_wheel_joint", 0.0),
                                 angles.get("left_wheel_joint", 0.0)))
            del self.samples[:-2000]
            self.lock.notify_all()

    def wait_for(self, condition, timeout, after=0.0):
        """The first sample stamped after `after` [s] for which condition(sample) holds, or None
        after timeout [s]."""
        deadline = rospy.get_time() + timeout
        with self.lock:
            while not rospy.is_shutdown():
                for sample in self.samples:
                    if sample[0] > after and condition(sample):
                        return sample
                if rospy.get_time() >= deadline:
                    return None
                self.lock.wait(0.05)
        return None

    def since(self, stamp):
        with self.lock:
            return [s for s in self.samples if s[0] >= stamp]


def run(command):
    result = subprocess.run(command, shell=True, capture_output=True, text=True)
    if result.returncode != 0:
        raise RuntimeError(f"'{command}' failed: {result.stderr.strip()}")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--link-down", required=True)
    parser.add_argument("--link-up", required=True)
    args = parser.parse_args(rospy.myargv()[1:])
    rospy.init_node("two_machines_test")
    board = Board()
    driver_status = []  # the driver's /diagnostics statuses, as they come
    rospy.Subscriber("/diagnostics", DiagnosticArray, lambda msg: driver_status.extend(
        s for s in msg.status if s.name == "motor_driver: motors and link"))
    links = set()  # (parent, child) seen on /tf
    rospy.Subscriber("/tf", TFMessage, lambda msg: links.update(
        (t.header.frame_id, t.child_frame_id) for t in msg.transforms))
    mission = Mission(max_linear_speed=rospy.get_param("max_linear_speed", 0.5))
    failures = []

    if not mission.wait_until_ready(WAIT):
        print(f"FAILED: no /simulator/ground_truth or planner map across the link in {WAIT:.0f} s")
        return 1
    if board.wait_for(lambda _: True, WAIT) is None:
        print("FAILED: no fake_motor_board/wheels")
        return 1
    # The pose the planner starts from: map -> odom from the workstation, odom -> base_link from
    # the robot's driver.
    deadline = rospy.get_time() + WAIT
    while not {("map", "odom"), ("odom", "base_link")} <= links:
        if rospy.get_time() > deadline or rospy.is_shutdown():
            print(f"FAILED: no tf map -> odom -> base_link in {WAIT:.0f} s (seen: {links})")
            return 1
        rospy.sleep(0.1)
    cmd_timeout = rospy.get_param("/motor_driver/cmd_timeout")
    wheel_radius = rospy.get_param("wheel_radius")  # config/robot.yaml, loaded by robot.launch

    first = mission.go_to(2.5, 1.0, 0.0)
    print(f"goal 1 across the link: {first.summary()}")
    if not first.reached:
        print(f"FAILED: goal 1 not reached: {first.reason}")
        return 1

    # A far goal; cut the link once the board's wheels turn at speed.
    sent = mission.send_goal(8.5, 6.5, 1.5708).to_sec()
    moving = board.wait_for(lambda s: min(s[1], s[2]) > MOVING_WHEEL_SPEED, WAIT, after=sent)
    if moving is None:
        print(f"FAILED: the wheels never reached {MOVING_WHEEL_SPEED} rad/s towards goal 2")
        return 1
    cut = rospy.get_time()
    run(args.link_down)
    speed_at_cut = [s for s in board.since(sent) if s[0] <= cut][-1]
    try:
        stopped = board.wait_for(lambda s: max(abs(s[1]), abs(s[2])) < STOPPED_WHEEL_SPEED,
                                 cmd_timeout + STOP_MARGIN + 10.0, after=cut)
        if stopped is not None:
            rospy.sleep(HOLD_DOWN)
            after = [s for s in board.since(stopped[0]) if s[0] > stopped[0]]
            creep = max(max(abs(s[1]), abs(s[2])) for s in after)
            turned = max(max(abs(s[3] - stopped[3]), abs(s[4] - stopped[4])) for s in after)
            seen = len(driver_status)
            deadline = rospy.get_time() + 3.0  # /diagnostics come once a second
            while len(driver_status) == seen and rospy.get_time() < deadline:
                rospy.sleep(0.05)
            status_down = driver_status[-1] if len(driver_status) > seen else None
    finally:
        run(args.link_up)
    if stopped is None:
        print("FAILED: the motors did not stop after the link was cut")
        return 1
    stop_delay = stopped[0] - cut
    print(f"link cut with the wheels at {speed_at_cut[1]:.2f} / {speed_at_cut[2]:.2f} rad/s: "
          f"stopped {stop_delay:.3f} s later (bound cmd_timeout {cmd_timeout:.2f} + "
          f"{STOP_MARGIN:.2f} s); largest wheel speed over the next {HOLD_DOWN:.1f} s with the "
          f"link down: {creep:.3f} rad/s, the wheels turned by at most {turned:.4f} rad "
          f"({turned * wheel_radius * 1000.0:.2f} mm at the rim)")
    if stop_delay > cmd_timeout + STOP_MARGIN:
        failures.append(f"stopped {stop_delay:.3f} s after the cut, more than "
                        f"{cmd_timeout + STOP_MARGIN:.2f} s")
    if turned * wheel_radius >= STILL_RIM_TRAVEL:
        failures.append(f"the wheels moved again with the link down: turned by {turned:.4f} rad "
                        f"({turned * wheel_radius * 1000.0:.2f} mm at the rim, bound "
                        f"{STILL_RIM_TRAVEL * 1000.0:.1f} mm; peak {creep:.3f} rad/s)")
    if status_down is None:
        failures.append("no /diagnostics from the driver with the link down")
    else:
        print(f"driver diagnostics with the link down: level {status_down.level}: "
              f"{status_down.message}")
        if status_down.level != DiagnosticStatus.WARN or "watchdog" not in status_down.message:
            failures.append(f"the driver's diagnostics with the link down say level "
                            f"{status_down.level}: {status_down.message}")

    third = mission.go_to(1.0, 1.0, 0.0)
    print(f"goal 3 after the link came back: {third.summary()}")
    if not third.reached:
        failures.append(f"goal 3 not reached after the link came back: {third.reason}")
    if mission.collisions:
        failures.append(f"{mission.collisions} collisions")
    for failure in failures:
        print(f"FAILED: {failure}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
