"""Sends navigation goals to a running diff_drive_nav system and measures how each went.

Goals go through the move_base action (actionlib.SimpleActionClient on `move_base`, as any
move_base client): the result and its status text say whether and why a goal failed.

Used by scripts/demo (through the demo_mission node) and by the end-to-end rostests, so that
the demo's summary and the tests' verdicts come from the same measurements. Every wait is
bounded: a goal gets 2 x plan length / max_linear_speed plus a margin.
"""
import collections
import math
import threading

import actionlib
import rospy
from actionlib_msgs.msg import GoalStatus
from move_base_msgs.msg import MoveBaseAction, MoveBaseGoal
from nav_msgs.msg import OccupancyGrid, Odometry, Path
from std_msgs.msg import Bool
from tf2_msgs.msg import TFMessage

from diff_drive_nav.msg import ControllerState

# Extra time granted to every goal on top of 2 x length / speed: turning in place at the start,
# the final settling, and a loaded 2-core machine [s].
GOAL_TIME_MARGIN = 30.0
# How long to wait for the planner to answer a goal [s].
PLAN_TIMEOUT = 15.0
# Speeds below these count as "at rest" [m/s, rad/s].
REST_LINEAR_SPEED = 0.005
REST_ANGULAR_SPEED = 0.01
# The acceleration is the change of the true forward speed over this much simulated time (the
# ground truth's stamps), not between two consecutive samples: on a loaded machine the control
# nodes can miss a few cycles while the simulator runs on, and the motors' answer to the late
# command then shows as a spike one sample wide that no command asked for. Over the window the
# speed can change by no more than the commanded acceleration allows, plus the motors' lag [s].
ACCELERATION_WINDOW = 0.25


def yaw_of(quaternion):
    """Yaw [rad] of a geometry_msgs/Quaternion."""
    q = quaternion
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def wrap(angle):
    """Angle wrapped to (-pi, pi]."""
    wrapped = math.remainder(angle, 2.0 * math.pi)
    return wrapped + 2.0 * math.pi if wrapped <= -math.pi else wrapped


def distance_to_polyline(x, y, points):
    """Distance [m] from (x, y) to the nearest point of a polyline [(x, y), ...]."""
    if len(points) == 1:
        return math.hypot(x - points[0][0], y - points[0][1])
    best = float("inf")
    for (ax, ay), (bx, by) in zip(points, points[1:]):
        dx, dy = bx - ax, by - ay
        length_squared = dx * dx + dy * dy
        t = 0.0 if length_squared == 0.0 else ((x - ax) * dx + (y - ay) * dy) / length_squared
        t = min(1.0, max(0.0, t))
        best = min(best, math.hypot(x - (ax + t * dx), y - (ay + t * dy)))
    return best


def plan_turns(path, heading, goal_yaw, min_step=0.01):
    """The turns a robot facing `heading` [rad] has to make to drive a nav_msgs/Path forward and
    end at goal_yaw: (from heading to the first step's direction, from the last step's direction
    to goal_yaw), each |.| [rad]; steps shorter than min_step [m] do not count. (0, |goal_yaw -
    heading|) for a path without such a step."""
    points = [(p.pose.position.x, p.pose.position.y) for p in path.poses]
    steps = [(b[0] - a[0], b[1] - a[1]) for a, b in zip(points, points[1:])
             if math.hypot(b[0] - a[0], b[1] - a[1]) >= min_step]
    if not steps:
        return 0.0, abs(wrap(goal_yaw - heading))
    first = math.atan2(steps[0][1], steps[0][0])
    last = math.atan2(steps[-1][1], steps[-1][0])
    return abs(wrap(first - heading)), abs(wrap(goal_yaw - last))


def path_length(path):
    """Length [m] of a nav_msgs/Path's polyline."""
    points = [(p.pose.position.x, p.pose.position.y) for p in path.poses]
    return sum(math.hypot(b[0] - a[0], b[1] - a[1]) for a, b in zip(points, points[1:]))


class GoalResult:
    """What happened to one goal."""

    def __init__(self, goal):
        self.goal = goal  # (x, y, yaw)
        self.planned = False
        self.plan_length = 0.0
        self.reached = False
        self.time_to_goal = float("nan")
        self.position_error = float("nan")
        self.heading_error = float("nan")
        self.at_rest = False
        # The turns the plan asks for (plan_turns): before it, from the heading when the goal
        # was sent, and at its end to the goal's yaw [rad]
        self.start_turn = 0.0
        self.final_turn = 0.0
        self.max_trail_deviation = 0.0  # largest distance of the true pose from ~path [m]
        # largest |dv/dt| of the true forward speed over ACCELERATION_WINDOW of simulated time
        self.max_acceleration = 0.0  # [m/s^2]
        self.reason = ""

    def summary(self):
        x, y, yaw = self.goal
        head = f"goal ({x:.2f}, {y:.2f}, {yaw:.2f})"
        if not self.planned:
            return f"{head}: no plan ({self.reason})"
        return (f"{head}: plan {self.plan_length:.2f} m, "
                f"{'reached' if self.reached else 'NOT reached'} in {self.time_to_goal:.1f} s, "
                f"final error {1000.0 * self.position_error:.1f} mm / "
                f"{math.degrees(self.heading_error):.2f} deg, "
                f"trail within {1000.0 * self.max_trail_deviation:.1f} mm of the trajectory"
                + ("" if self.reached else f" ({self.reason})"))


class Mission:
    """Talks to the system through its public topics (CONTRACT.md)."""

    def __init__(self, max_linear_speed=0.5, xy_tolerance=0.02, yaw_tolerance=0.03):
        self.max_linear_speed = max_linear_speed
        self.xy_tolerance = xy_tolerance
        self.yaw_tolerance = yaw_tolerance
        self._lock = threading.Condition()
        self._truth = None
        self._plan = None
        self._plan_received = None
        self._state = None
        self._planner_has_map = False
        self._trajectory_points = []
        self._max_deviation = 0.0
        self._max_acceleration = 0.0
        self._speeds = collections.deque()  # (stamp [s], true forward speed [m/s])
        self.collisions = 0
        self.collided = False
        self._tf_parents = {}  # child frame -> parent frame, as /tf and /tf_static link them
        self._global_frame = rospy.get_param("/move_base/global_frame", "map")
        self._robot_frame = rospy.get_param("/move_base/robot_frame", "base_link")
        self._client = actionlib.SimpleActionClient("move_base", MoveBaseAction)
        rospy.Subscriber("/tf", TFMessage, self._on_tf, queue_size=50)
        rospy.Subscriber("/tf_static", TFMessage, self._on_tf, queue_size=10)
        rospy.Subscriber("/simulator/ground_truth", Odometry, self._on_truth)
        rospy.Subscriber("/plan", Path, self._on_plan)
        rospy.Subscriber("/controller/state", ControllerState, self._on_state)
        rospy.Subscriber("/simulator/collision", Bool, self._on_collision)
        rospy.Subscriber("/prm_planner/inflated_map", OccupancyGrid, self._on_inflated_map)
        rospy.Subscriber("/trajectory_generator/path", Path, self._on_trajectory_path)

    # --- callbacks -------------------------------------------------------------------------
    def _on_tf(self, msg):
        with self._lock:
            for link in msg.transforms:
                self._tf_parents[link.child_frame_id.lstrip("/")] = link.header.frame_id.lstrip("/")
            self._lock.notify_all()

    def _robot_in_global_frame(self):
        """Whether tf links move_base's robot frame to its global frame (under the lock)."""
        frame, seen = self._robot_frame, set()
        while frame != self._global_frame:
            if frame in seen or frame not in self._tf_parents:
                return False
            seen.add(frame)
            frame = self._tf_parents[frame]
        return True

    def _on_truth(self, msg):
        with self._lock:
            self._track_acceleration(msg.header.stamp.to_sec(), msg.twist.twist.linear.x)
            self._truth = msg
            if self._trajectory_points:
                p = msg.pose.pose.position
                deviation = distance_to_polyline(p.x, p.y, self._trajectory_points)
                self._max_deviation = max(self._max_deviation, deviation)
            self._lock.notify_all()

    def _track_acceleration(self, stamp, speed):
        """Updates the peak of (v(t) - v(t - w)) / w, w >= ACCELERATION_WINDOW (under the lock)."""
        if self._speeds and stamp <= self._speeds[-1][0]:
            if stamp < self._speeds[-1][0]:
                self._speeds.clear()  # the clock went back (a restarted simulator)
            else:
                return  # a repeated stamp
        self._speeds.append((stamp, speed))
        # Keep the latest sample at least one window old as the reference.
        while len(self._speeds) > 1 and self._speeds[1][0] <= stamp - ACCELERATION_WINDOW:
            self._speeds.popleft()
        then, speed_then = self._speeds[0]
        if stamp - then >= ACCELERATION_WINDOW:
            acceleration = abs(speed - speed_then) / (stamp - then)
            self._max_acceleration = max(self._max_acceleration, acceleration)

    def _on_trajectory_path(self, msg):
        with self._lock:
            self._trajectory_points = [(q.pose.position.x, q.pose.position.y) for q in msg.poses]

    def _on_plan(self, msg):
        with self._lock:
            self._plan = msg
            self._plan_received = rospy.get_rostime()
            self._lock.notify_all()

    def _on_state(self, msg):
        with self._lock:
            self._state = msg
            self._lock.notify_all()

    def _on_inflated_map(self, _msg):
        with self._lock:
            self._planner_has_map = True
            self._lock.notify_all()

    def _on_collision(self, msg):
        with self._lock:
            if msg.data and not self.collided:
                self.collisions += 1
            self.collided = msg.data

    # --- waiting ---------------------------------------------------------------------------
    def _wait_for(self, condition, timeout):
        """Waits until condition() holds (checked under the lock) or timeout [s] of ROS time."""
        deadline = rospy.get_rostime() + rospy.Duration(timeout)
        with self._lock:
            while not condition():
                if rospy.is_shutdown() or rospy.get_rostime() >= deadline:
                    return False
                self._lock.wait(0.1)
            return True

    def wait_until_ready(self, timeout=60.0):
        """Waits for the simulator's ground truth, the planner's map, the move_base server and tf
        from the robot's frame to the map: a goal sent before the robot has a pose in the map is
        aborted at once ("no transform"), and with the clock in lockstep the first simulated
        seconds can pass before the odometry's first transform."""
        return (self._wait_for(lambda: self._truth is not None and self._planner_has_map
                               and self._robot_in_global_frame(), timeout)
                and self._client.wait_for_server(rospy.Duration(timeout)))

    def wait_for_goal_listeners(self, count, timeout=30.0):
        """Waits until count subscribers (move_base and, say, a bag recorder) are connected to the
        action's goal topic: a goal sent before a subscriber's connection is up never reaches it."""
        publisher = self._client.action_client.pub_goal
        return self._wait_for(lambda: publisher.get_num_connections() >= count, timeout)

    def pose(self):
        """True pose (x, y, yaw) from the simulator."""
        with self._lock:
            p = self._truth.pose.pose
            return p.position.x, p.position.y, yaw_of(p.orientation)

    def _truth_at_rest(self):
        twist = self._truth.twist.twist
        return abs(twist.linear.x) < REST_LINEAR_SPEED and abs(twist.angular.z) < REST_ANGULAR_SPEED

    def _errors(self, goal):
        p = self._truth.pose.pose
        position_error = math.hypot(p.position.x - goal[0], p.position.y - goal[1])
        heading_error = abs(wrap(yaw_of(p.orientation) - goal[2]))
        return position_error, heading_error

    # --- goals -----------------------------------------------------------------------------
    def send_goal(self, x, y, yaw):
        """Sends a move_base goal (preempting the running one); returns the time it was sent."""
        goal = MoveBaseGoal()
        goal.target_pose.header.frame_id = "map"
        goal.target_pose.header.stamp = rospy.get_rostime()
        goal.target_pose.pose.position.x = x
        goal.target_pose.pose.position.y = y
        goal.target_pose.pose.orientation.z = math.sin(yaw / 2.0)
        goal.target_pose.pose.orientation.w = math.cos(yaw / 2.0)
        sent = rospy.get_rostime()
        self._client.send_goal(goal)
        return sent

    def _goal_done(self):
        return self._client.get_state() not in (GoalStatus.PENDING, GoalStatus.ACTIVE,
                                                GoalStatus.PREEMPTING, GoalStatus.RECALLING)

    def _goal_text(self):
        state = self._client.get_state()
        return f"{GoalStatus.to_string(state)}: {self._client.get_goal_status_text()}"

    def go_to(self, x, y, yaw):
        """Sends one goal and waits (bounded) for the plan and the arrival; returns GoalResult."""
        result = GoalResult((x, y, yaw))
        with self._lock:
            self._trajectory_points = []
            self._max_deviation = 0.0
            self._max_acceleration = 0.0
            start_heading = yaw_of(self._truth.pose.pose.orientation) if self._truth else 0.0
        sent = self.send_goal(x, y, yaw)

        def planned():
            return self._plan_received is not None and self._plan_received >= sent and self._plan.poses

        if not self._wait_for(lambda: planned() or self._goal_done(), PLAN_TIMEOUT):
            result.reason = f"no /plan within {PLAN_TIMEOUT:.0f} s"
            return result
        with self._lock:
            plan = self._plan if planned() else None
        if plan is None:
            result.reason = f"no plan, the goal ended {self._goal_text()}"
            return result
        result.planned = True
        result.plan_length = path_length(plan)
        result.start_turn, result.final_turn = plan_turns(plan, start_heading, yaw)
        budget = 2.0 * result.plan_length / self.max_linear_speed + GOAL_TIME_MARGIN

        def arrived():
            if self._client.get_state() != GoalStatus.SUCCEEDED:
                return False
            if self._state is None or not self._state.goal_reached or self._state.header.stamp < sent:
                return False
            position_error, heading_error = self._errors(result.goal)
            return (position_error <= self.xy_tolerance and heading_error <= self.yaw_tolerance
                    and self._truth_at_rest())

        result.reached = self._wait_for(arrived, budget)
        result.time_to_goal = (rospy.get_rostime() - sent).to_sec()
        with self._lock:
            result.position_error, result.heading_error = self._errors(result.goal)
            result.at_rest = self._truth_at_rest()
            result.max_trail_deviation = self._max_deviation
            result.max_acceleration = self._max_acceleration
        if not result.reached:
            result.reason = (f"not within tolerance and at rest after {budget:.0f} s, the goal "
                             f"{self._goal_text()}")
        return result

    def wait_until_moving(self, speed, timeout):
        """Waits until the true forward speed exceeds speed [m/s]; False after timeout [s]."""
        return self._wait_for(lambda: abs(self._truth.twist.twist.linear.x) > speed, timeout)

    def stays_still(self, duration, tolerance=0.01):
        """True when the robot moves less than tolerance [m] over duration [s] of ROS time."""
        start = self.pose()
        end_time = rospy.get_rostime() + rospy.Duration(duration)
        moved = 0.0
        while rospy.get_rostime() < end_time and not rospy.is_shutdown():
            x, y, _ = self.pose()
            moved = max(moved, math.hypot(x - start[0], y - start[1]))
            rospy.sleep(0.05)
        return moved < tolerance
