#!/usr/bin/env python3
"""rostest of bag:=true (sim.launch, navigation.launch): drive to ~goal, shut the recorder down
(which closes the bag), then the bag ~bag_file must hold a message on every topic of ~topics, tf's map -> odom
and odom -> ~base_frame, and on /controller/state the arrival at the goal (the last state says
goal reached). The bag is removed when all of it holds. Every wait is bounded.
"""
import os
import time
import unittest
import xmlrpc.client

import rosbag
import rosgraph
import rosnode
import rospy
import rostest

from diff_drive_nav.mission import Mission
from diff_drive_nav.rostest_fixture import wait_until

CLOSE_WAIT = 30.0  # bound on the recorder closing the bag after its shutdown [s of wall time]
DELIVERY_WAIT = 30.0  # bound on the recorder receiving what was sent to it [s of wall time]


def connection_counts(node, topic, peer, outbound):
    """Messages the roscpp node has sent to (outbound) or received from peer on topic, on their
    connection, from node's bus statistics (the getBusInfo / getBusStats calls of the ROS slave
    API); None while there is no such connection. peer: a node name (outbound) or its API URI
    (inbound)."""
    master = rosgraph.Master("/test_bag")
    api = xmlrpc.client.ServerProxy(rosnode.get_api_uri(master, node, skip_cache=True))
    _, _, info = api.getBusInfo("/test_bag")
    ids = [c[0] for c in info
           if c[4] == topic and c[2] == ("o" if outbound else "i") and c[1] == peer]
    if not ids:
        return None
    # roscpp (the controller, rosbag record) answers [publications, subscriptions] without the
    # status code: a publication [topic, [[id, bytes, data bytes, messages, 0], ...]], a
    # subscription [topic, [[id, bytes, messages, drops, 0], ...]].
    stats = api.getBusStats("/test_bag")
    for name, connections in stats[0 if outbound else 1]:
        if name == topic:
            for connection in connections:
                if connection[0] == ids[0]:
                    return connection[3] if outbound else connection[2]
    return None


def wait_for_delivery(publisher, subscriber, topic, timeout):
    """Waits until subscriber has received every message publisher had sent it on topic when
    called: what is in flight or still in the subscriber's socket reaches it. Whether it did."""
    sent = connection_counts(publisher, topic, subscriber, outbound=True)
    if sent is None:
        return False
    master = rosgraph.Master("/test_bag")
    publisher_uri = rosnode.get_api_uri(master, publisher, skip_cache=True)
    return wait_until(lambda: (connection_counts(subscriber, topic, publisher_uri, outbound=False)
                               or 0) >= sent, timeout, period=0.1, wall_clock=True)


class Bag(unittest.TestCase):
    def test_bag_holds_the_navigation_topics(self):
        rospy.init_node("test_bag")
        bag_file = rospy.get_param("~bag_file")
        topics = rospy.get_param("~topics")
        base_frame = rospy.get_param("~base_frame", "base_link")
        mission = Mission(max_linear_speed=rospy.get_param("max_linear_speed", 0.5),
                          xy_tolerance=rospy.get_param("/controller/xy_tolerance", 0.02),
                          yaw_tolerance=rospy.get_param("/controller/yaw_tolerance", 0.03))
        self.assertTrue(mission.wait_until_ready(), "no ground truth or planner map in 60 s")
        # The one goal is sent once: it is in the bag only if the recorder is connected by then.
        self.assertTrue(mission.wait_for_goal_listeners(2),
                        "move_base and /bag_recorder not both connected to /move_base/goal in 30 s")
        result = mission.go_to(*rospy.get_param("~goal"))
        self.assertTrue(result.reached, result.summary())
        # The last states (the arrival) reach the recorder before it is shut down.
        self.assertTrue(
            wait_for_delivery("/controller", "/bag_recorder", "/controller/state", DELIVERY_WAIT),
            "/bag_recorder did not receive the states /controller sent it in "
            f"{DELIVERY_WAIT:.0f} s")

        _, failed = rosnode.kill_nodes(["/bag_recorder"])
        self.assertEqual(failed, [], "the recorder /bag_recorder is not running (could it not "
                         f"open {bag_file}?)")
        # Wall time: with the recorder gone nothing may be left to drive a simulated clock.
        deadline = time.monotonic() + CLOSE_WAIT
        while not os.path.exists(bag_file) or os.path.exists(bag_file + ".active"):
            self.assertLess(time.monotonic(), deadline,
                            f"{bag_file} not closed {CLOSE_WAIT:.0f} s after the recorder's shutdown")
            time.sleep(0.1)

        with rosbag.Bag(bag_file) as bag:
            info = bag.get_type_and_topic_info().topics
            for topic in topics:
                self.assertIn(topic, info, f"{topic} not in the bag (it has {sorted(info)})")
                self.assertGreater(info[topic].message_count, 0, f"no message on {topic}")
            links = set()
            for _, msg, _ in bag.read_messages(topics=["/tf"]):
                links.update((t.header.frame_id, t.child_frame_id) for t in msg.transforms)
            self.assertIn(("map", "odom"), links, "no map -> odom in the bag's /tf")
            self.assertIn(("odom", base_frame), links, f"no odom -> {base_frame} in the bag's /tf")
            states = [msg for _, msg, _ in bag.read_messages(topics=["/controller/state"])]
            self.assertTrue(states and states[-1].goal_reached,
                            "the bag's last /controller/state does not say goal reached")
        os.remove(bag_file)


if __name__ == "__main__":
    rostest.rosrun("diff_drive_nav", "bag", Bag)
