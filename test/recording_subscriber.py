"""Test subscriber: takes raw messages on the given topics until each has the expected count,
then prints {topic: [payload hex, ...]} as JSON. Arguments: TOPIC=TYPE=COUNT ..."""
import json
import sys

import rclpy
from rclpy.node import Node
from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy

from tether_sim.recording.msg_definitions import message_class


def main():
    expected = {}
    with rclpy.init():
        node = Node('recording_test_subscriber')
        received = {}
        qos = QoSProfile(history=HistoryPolicy.KEEP_ALL, reliability=ReliabilityPolicy.RELIABLE)
        for spec in sys.argv[1:]:
            topic, type_name, count = spec.split('=')
            expected[topic] = int(count)
            received[topic] = []
            node.create_subscription(message_class(type_name), topic,
                                     lambda data, t=topic: received[t].append(data.hex()),
                                     qos, raw=True)
        while any(len(received[t]) < n for t, n in expected.items()):
            rclpy.spin_once(node, timeout_sec=0.1)
        print(json.dumps(received), flush=True)
        node.destroy_node()


if __name__ == '__main__':
    main()
