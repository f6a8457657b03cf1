#!/usr/bin/env python3
"""rostest: teleop_keyboard driven through a real terminal.

Each case starts the node in a tmux session of its own (a private tmux server, so the node sees a
real pseudo-terminal as a person's ssh session would), presses keys with `tmux send-keys` and
checks the Twist messages on teleop/cmd_vel, the exit status and that the terminal's settings are
the same after the node as before it. Every wait is bounded.
"""
import math
import os
import shlex
import shutil
import signal
import subprocess
import tempfile
import threading
import time
import unittest
import xmlrpc.client

import rosgraph
import roslib.packages
import rospy
import rostest
from geometry_msgs.msg import Twist

PKG = 'diff_drive_nav'
WAIT = 15.0  # bound of every wait for a condition [s]
TOLERANCE = 1e-6
# Robot limits passed to the node as private overrides of config/robot.yaml's values.
MAX_LINEAR = 0.3  # [m/s]
MAX_ANGULAR = 2.0  # [rad/s]


def wait_for(condition, what):
    deadline = time.monotonic() + WAIT
    while time.monotonic() < deadline:
        if condition():
            return
        time.sleep(0.02)
    if not condition():
        raise AssertionError('timed out after %.0f s waiting for %s' % (WAIT, what))


class Listener:
    """Records the Twists on teleop/cmd_vel."""

    def __init__(self):
        self._lock = threading.Lock()
        self._messages = []
        self.subscriber = rospy.Subscriber('teleop/cmd_vel', Twist, self._on_twist)

    def _on_twist(self, twist):
        with self._lock:
            self._messages.append((twist.linear.x, twist.angular.z))

    def count(self):
        with self._lock:
            return len(self._messages)

    def since(self, index):
        with self._lock:
            return self._messages[index:]

    def wait_for_command(self, since, v, omega):
        def seen():
            return any(math.isclose(m[0], v, abs_tol=TOLERANCE) and
                       math.isclose(m[1], omega, abs_tol=TOLERANCE) for m in self.since(since))
        wait_for(seen, 'v = %g, omega = %g on teleop/cmd_vel (got %s)' %
                 (v, omega, self.since(since)[-5:]))


class TerminalSession:
    """teleop_keyboard in a tmux pane; `stty -g` before and after, and the exit status, to files."""

    def __init__(self, node_name, arguments=()):
        self.node_name = node_name
        self.folder = tempfile.mkdtemp(prefix='teleop_tmux_')
        self.socket = os.path.join(self.folder, 'tmux.socket')
        executable = roslib.packages.find_node(PKG, 'teleop_keyboard')[0]
        node = ' '.join(shlex.quote(part) for part in [
            executable, '__name:=' + node_name,
            '_max_linear_speed:=%g' % MAX_LINEAR, '_max_angular_speed:=%g' % MAX_ANGULAR] +
            list(arguments))
        files = {name: shlex.quote(os.path.join(self.folder, name))
                 for name in ('before', 'after', 'status')}
        script = ('stty -g > {before}; {node}; echo $? > {status}.part; stty -g > {after}; '
                  'mv {status}.part {status}; sleep 60').format(node=node, **files)
        self._tmux('new-session', '-d', '-x', '120', '-y', '30', 'sh -c %s' % shlex.quote(script))

    def _tmux(self, *arguments):
        subprocess.run(['tmux', '-S', self.socket] + list(arguments), check=True,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                       env=dict(os.environ, TERM='xterm'))

    def press(self, *keys):
        """tmux key names: letters, Space, Left, Up, C-c, ..."""
        self._tmux('send-keys', *keys)

    def screen(self):
        return subprocess.run(['tmux', '-S', self.socket, 'capture-pane', '-p'],
                              capture_output=True, text=True).stdout

    def pid(self):
        """The node's process id, asked from the node itself through its ROS API."""
        master = rosgraph.Master('/teleop_keyboard_tmux')
        uri = master.lookupNode('/' + self.node_name)
        return xmlrpc.client.ServerProxy(uri).getPid('/teleop_keyboard_tmux')[2]

    def exit_status(self):
        path = os.path.join(self.folder, 'status')
        wait_for(lambda: os.path.exists(path), 'the node to exit (screen:\n%s)' % self.screen())
        with open(path) as status:
            return int(status.read())

    def settings(self, name):
        with open(os.path.join(self.folder, name)) as settings:
            return settings.read().strip()

    def close(self):
        subprocess.run(['tmux', '-S', self.socket, 'kill-server'],
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        shutil.rmtree(self.folder, ignore_errors=True)


class TeleopKeyboardTerminalTest(unittest.TestCase):
    sessions = 0

    def setUp(self):
        self.listener = Listener()
        self.session = None
        self.start_session()

    def start_session(self, arguments=()):
        if self.session:
            # The old node must be gone, so that its final zero cannot be taken for the new one's.
            pid = self.session.pid()
            self.session.close()
            wait_for(lambda: not os.path.exists('/proc/%d' % pid), 'the previous node to exit')
        TeleopKeyboardTerminalTest.sessions += 1
        self.session = TerminalSession('teleop_keyboard_%d' % TeleopKeyboardTerminalTest.sessions,
                                       arguments)
        wait_for(lambda: self.listener.subscriber.get_num_connections() > 0,
                 'teleop_keyboard to publish teleop/cmd_vel (screen:\n%s)' % self.session.screen())
        wait_for(lambda: 'speed levels' in self.session.screen(), 'the key help and status line')

    def tearDown(self):
        self.session.close()
        self.listener.subscriber.unregister()

    def press_and_expect(self, keys, v, omega):
        since = self.listener.count()
        self.session.press(*keys)
        self.listener.wait_for_command(since, v, omega)

    def assert_stopped_and_restored(self, since):
        self.listener.wait_for_command(since, 0.0, 0.0)
        self.assertEqual(self.session.exit_status(), 0)
        self.assertEqual(self.session.settings('after'), self.session.settings('before'),
                         'the terminal settings were not restored')

    def test_keys_drive_within_the_limits_and_x_quits(self):
        self.press_and_expect(['w'], 0.2, 0.0)
        # The command repeats while the robot moves, without further keys.
        since = self.listener.count()
        wait_for(lambda: len(self.listener.since(since)) >= 5, 'the command to repeat')
        self.assertTrue(all(math.isclose(m[0], 0.2) for m in self.listener.since(since)))
        self.press_and_expect(['Left'], 0.2, 1.0)  # arrow key: an arc to the left
        self.press_and_expect(['+'], 0.25, 1.25)
        self.press_and_expect(['q', 'q', 'q', 'q', 'q'], MAX_LINEAR, MAX_ANGULAR)
        self.press_and_expect(['Down'], -MAX_LINEAR, 0.0)
        self.press_and_expect(['Space'], 0.0, 0.0)
        self.press_and_expect(['d'], 0.0, -MAX_ANGULAR)  # on the spot
        self.press_and_expect(['z'], 0.0, -(MAX_ANGULAR - 0.25))
        since = self.listener.count()
        self.session.press('x')
        self.assert_stopped_and_restored(since)

    def test_ctrl_c_stops_and_restores_the_terminal(self):
        self.press_and_expect(['Up'], 0.2, 0.0)
        since = self.listener.count()
        self.session.press('C-c')
        self.assert_stopped_and_restored(since)

    def test_sigterm_stops_and_restores_the_terminal(self):
        self.press_and_expect(['a'], 0.0, 1.0)
        since = self.listener.count()
        os.kill(self.session.pid(), signal.SIGTERM)
        self.assert_stopped_and_restored(since)

    def test_a_hung_up_terminal_stops_the_robot(self):
        self.press_and_expect(['s'], -0.2, 0.0)
        pid = self.session.pid()
        since = self.listener.count()
        self.session.close()  # the pane's terminal goes away: SIGHUP, like a dropped ssh link
        self.listener.wait_for_command(since, 0.0, 0.0)
        wait_for(lambda: not os.path.exists('/proc/%d' % pid), 'the node to exit')

    def test_a_key_timeout_stops_the_robot_when_no_key_comes(self):
        self.start_session(['_key_timeout:=0.5'])
        self.press_and_expect(['w'], 0.2, 0.0)
        since = self.listener.count()
        self.listener.wait_for_command(since, 0.0, 0.0)  # no key pressed after w
        wait_for(lambda: 'command v = +0.00 m/s, omega = +0.00 rad/s' in self.session.screen(),
                 'the status line to show the stop')

    def test_refuses_to_run_without_a_terminal(self):
        executable = roslib.packages.find_node(PKG, 'teleop_keyboard')[0]
        result = subprocess.run([executable, '__name:=teleop_keyboard_no_tty'],
                                stdin=subprocess.DEVNULL, capture_output=True, text=True,
                                timeout=WAIT)
        self.assertNotEqual(result.returncode, 0)
        self.assertIn('not a terminal', result.stderr + result.stdout)


if __name__ == '__main__':
    rospy.init_node('teleop_keyboard_tmux')
    rostest.rosrun(PKG, 'teleop_keyboard_tmux', TeleopKeyboardTerminalTest)
