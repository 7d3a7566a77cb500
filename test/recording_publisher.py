"""Test publisher: a few standard types on the topics a run would have, with /clock.

Waits until every topic has a subscriber (the recorder), publishes ``--steps`` steps (one
/clock, two Odometry, one JointState, one MarkerArray each, stamped with the step's sim time),
declares its counts to the recorder, waits until everything is acknowledged and prints the
counts as JSON. With ``--forever`` it keeps publishing until it is stopped.
"""
import argparse
import json
import time

import rclpy
from nav_msgs.msg import Odometry
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from visualization_msgs.msg import Marker, MarkerArray

from tether_sim.nodes.published_counts import PublishedCounter

STEP_NS = 100_000_000
QOS = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)


def stamp(msg_time, step):
    msg_time.sec, msg_time.nanosec = divmod(step * STEP_NS, 1_000_000_000)


def publish_step(node, counter, publishers, step):
    clock = Clock()
    stamp(clock.clock, step)
    counter.publish(publishers['/clock'], clock)
    for name in ('sat1', 'sat2'):
        odom = Odometry()
        stamp(odom.header.stamp, step)
        odom.header.frame_id = 'eci'
        odom.child_frame_id = name
        odom.pose.pose.position.x = float(step)
        counter.publish(publishers[f'/{name}/odom'], odom)
    joints = JointState(name=['tether12'], position=[1000.0 + step], velocity=[0.0], effort=[1.0])
    stamp(joints.header.stamp, step)
    counter.publish(publishers['/tethers'], joints)
    marker = Marker(ns='tethers', id=step % 3)
    stamp(marker.header.stamp, step)
    counter.publish(publishers['/markers'], MarkerArray(markers=[marker]))


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument('--steps', type=int, default=100)
    parser.add_argument('--forever', action='store_true')
    parser.add_argument('--period', type=float, default=0.0, help='wall seconds between steps')
    options = parser.parse_args()
    with rclpy.init():
        node = Node('recording_test_publisher')
        types = {'/clock': Clock, '/sat1/odom': Odometry, '/sat2/odom': Odometry,
                 '/tethers': JointState, '/markers': MarkerArray}
        publishers = {topic: node.create_publisher(t, topic, QOS) for topic, t in types.items()}
        counter = PublishedCounter(node)
        everyone = [*publishers.values(), counter.publisher]
        while any(p.get_subscription_count() == 0 for p in everyone):
            time.sleep(0.05)
        step = 0
        while options.forever or step < options.steps:
            publish_step(node, counter, publishers, step)
            step += 1
            time.sleep(options.period)
        counter.finish(recorders=1)   # the test's recorder has every message before this exits
        print(json.dumps({topic: step for topic in publishers}), flush=True)
        node.destroy_node()


if __name__ == '__main__':
    main()
