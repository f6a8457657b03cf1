"""Watches the localisation node against the simulator's ground truth.

Used by the localisation rostests and bench/bench_localization.py, so that the tests' verdicts
and the benchmark's figures come from the same measurement: every ~pose of the localizer is
compared with the true pose at its stamp (interpolated between the ground truths around it,
once both have arrived), and the raw wheel
odometry's error is measured the same way (its pose carried into the map at the start).
"""
import bisect
import math
import threading

import rospy
from geometry_msgs.msg import PoseWithCovarianceStamped
from nav_msgs.msg import Odometry

from diff_drive_nav.msg import LocalizationState

from diff_drive_nav.exploration_check import is_solid
from diff_drive_nav.mission import wrap, yaw_of

# Ground truth older than this is dropped from the history [s].
HISTORY = 5.0
# ErrorSeries.trace keeps one error this often [s of the stamps]: where and when an error
# grew, for a test's log.
TRACE_PERIOD = 1.0


def compose(a, b):
    """Pose b (x, y, yaw) given in frame a, expressed in a's parent."""
    c, s = math.cos(a[2]), math.sin(a[2])
    return (a[0] + c * b[0] - s * b[1], a[1] + s * b[0] + c * b[1], wrap(a[2] + b[2]))


def inverse(a):
    c, s = math.cos(a[2]), math.sin(a[2])
    return (-(c * a[0] + s * a[1]), s * a[0] - c * a[1], -a[2])


def pose_of(msg_pose):
    return (msg_pose.position.x, msg_pose.position.y, yaw_of(msg_pose.orientation))


class ErrorSeries:
    """Position and heading errors of one estimate against the truth."""

    def __init__(self):
        self.position = []
        self.heading = []
        self.worst_at = None  # the true pose where the position error was largest
        self.worst_offset = None  # the estimate minus the truth there (x, y) [m]
        self._worst = -1.0
        # (stamp [s], true x, y [m], estimate - truth in x, y [m]), one per TRACE_PERIOD
        self.trace = []

    def add(self, estimate, truth, stamp=None):
        error = math.hypot(estimate[0] - truth[0], estimate[1] - truth[1])
        if stamp is not None and (not self.trace or stamp >= self.trace[-1][0] + TRACE_PERIOD):
            self.trace.append((stamp, truth[0], truth[1], estimate[0] - truth[0], estimate[1] - truth[1]))
        if error > self._worst:
            self._worst, self.worst_at = error, truth
            self.worst_offset = (estimate[0] - truth[0], estimate[1] - truth[1])
        self.position.append(error)
        self.heading.append(abs(wrap(estimate[2] - truth[2])))

    def count(self):
        return len(self.position)

    def rms(self):
        return math.sqrt(sum(e * e for e in self.position) / len(self.position)) if self.position else 0.0

    def worst(self):
        return max(self.position, default=0.0)

    def worst_heading(self):
        return max(self.heading, default=0.0)

    def trace_text(self):
        """The trace as text: 't: (x, y) dx dy' [s, m, cm] per sample."""
        return "; ".join(f"{t:.0f}: ({x:.2f}, {y:.2f}) {100 * dx:+.1f} {100 * dy:+.1f}"
                         for t, x, y, dx, dy in self.trace)

    def summary(self, name):
        return (f"{name}: {self.count()} poses, RMS {100 * self.rms():.2f} cm, worst "
                f"{100 * self.worst():.2f} cm, heading worst {math.degrees(self.worst_heading()):.2f} deg")


def compare_maps(built, truth, occupied):
    """A built map against the true one (their cells matched by position; both
    nav_msgs/OccupancyGrid): (the built map's known cells, the share of the true free cells it
    knows, the share of its known cells that agree with the truth: a wall (>= occupied) where
    the truth is solid (a wall or unknown), free where it is free)."""
    bi, ti = built.info, truth.info
    known = agree = 0
    known_truth_cells = set()
    for row in range(bi.height):
        y = bi.origin.position.y + (row + 0.5) * bi.resolution
        truth_row = int(math.floor((y - ti.origin.position.y) / ti.resolution))
        if not 0 <= truth_row < ti.height:
            continue
        for col in range(bi.width):
            value = built.data[row * bi.width + col]
            if value < 0:
                continue
            x = bi.origin.position.x + (col + 0.5) * bi.resolution
            truth_col = int(math.floor((x - ti.origin.position.x) / ti.resolution))
            if not 0 <= truth_col < ti.width:
                continue
            index = truth_row * ti.width + truth_col
            known += 1
            agree += (value >= occupied) == is_solid(truth.data[index], occupied)
            known_truth_cells.add(index)
    free = [i for i, v in enumerate(truth.data) if v == 0]
    seen = sum(1 for i in free if i in known_truth_cells) / len(free) if free else 0.0
    return known, seen, (agree / known if known else 0.0)


class LocalizationWatch:
    """Subscribes the truth, the localizer's ~pose and ~state and /odom; errors from `start` on."""

    def __init__(self, localizer="/localizer"):
        self._lock = threading.Condition()
        self._truth_stamps = []
        self._truths = []
        self._odom_origin = None  # map pose of the odom frame's origin, from the first odometry
        self._pending = []  # (stamp [s], "localizer" | "odom", pose) waiting for their truth
        self.localizer = ErrorSeries()
        self.odometry = ErrorSeries()
        self.recording = False
        self.state = None
        self.states_seen = set()
        self.match_times = []  # processing time of each scan [s of wall time]
        self.searches = 0  # scans that ran a correlative search
        rospy.Subscriber("/simulator/ground_truth", Odometry, self._on_truth)
        rospy.Subscriber(localizer + "/pose", PoseWithCovarianceStamped, self._on_pose)
        rospy.Subscriber(localizer + "/state", LocalizationState, self._on_state)
        rospy.Subscriber("/odom", Odometry, self._on_odom)

    def _truth_at(self, t):
        """True pose at time t [s], interpolated between the two truths around it; None when
        the history does not reach over t."""
        i = bisect.bisect_left(self._truth_stamps, t)
        if i >= len(self._truth_stamps) or (i == 0 and self._truth_stamps[0] > t):
            return None
        if self._truth_stamps[i] == t or i == 0:
            return self._truths[i]
        t0, t1 = self._truth_stamps[i - 1], self._truth_stamps[i]
        if t1 - t0 > 0.1:
            return None
        a, b = self._truths[i - 1], self._truths[i]
        f = (t - t0) / (t1 - t0)
        return (a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1]), wrap(a[2] + f * wrap(b[2] - a[2])))

    def _evaluate(self):
        """Compares the estimates waiting for a truth at or after their stamps (the truth and
        the estimates come on separate topics, in any order)."""
        latest = self._truth_stamps[-1] if self._truth_stamps else None
        keep = []
        for t, kind, estimate in self._pending:
            if latest is None or t > latest:
                keep.append((t, kind, estimate))
                continue
            truth = self._truth_at(t)
            if truth is None:
                continue
            if kind == "odom":
                if self._odom_origin is None:
                    self._odom_origin = compose(truth, inverse(estimate))
                if self.recording:
                    self.odometry.add(compose(self._odom_origin, estimate), truth, t)
            elif self.recording:
                self.localizer.add(estimate, truth, t)
        self._pending = keep

    def _on_truth(self, msg):
        with self._lock:
            self._truth_stamps.append(msg.header.stamp.to_sec())
            self._truths.append(pose_of(msg.pose.pose))
            while self._truth_stamps and self._truth_stamps[0] < self._truth_stamps[-1] - HISTORY:
                self._truth_stamps.pop(0)
                self._truths.pop(0)
            self._evaluate()
            self._lock.notify_all()

    def _on_pose(self, msg):
        with self._lock:
            self._pending.append((msg.header.stamp.to_sec(), "localizer", pose_of(msg.pose.pose)))

    def _on_odom(self, msg):
        with self._lock:
            self._pending.append((msg.header.stamp.to_sec(), "odom", pose_of(msg.pose.pose)))

    def _on_state(self, msg):
        with self._lock:
            self.state = msg
            self.states_seen.add(msg.state)
            if self.recording:
                self.match_times.append(msg.match_time)
                self.searches += int(msg.searched)
            self._lock.notify_all()

    def start(self):
        """Starts recording errors (from the next message on)."""
        with self._lock:
            self.localizer = ErrorSeries()
            self.odometry = ErrorSeries()
            self.match_times = []
            self.searches = 0
            self.recording = True

    def wait_for_state(self, name, timeout):
        """Waits until ~state says name; False after timeout [s of ROS time]."""
        deadline = rospy.get_rostime() + rospy.Duration(timeout)
        with self._lock:
            while self.state is None or self.state.state != name:
                if rospy.is_shutdown() or rospy.get_rostime() >= deadline:
                    return False
                self._lock.wait(0.1)
            return True

    def state_name(self):
        with self._lock:
            return self.state.state if self.state is not None else None
