"""TEST-ONLY: once TOPIC has at least MIN subscriptions, wait SETTLE_S and print the names of the
nodes subscribed to it as one JSON line (``SUBSCRIBERS [...]``), then those of each further
topic given (``SUBSCRIBERS_OF <topic> [...]``)."""
import json
import sys
import time

import rclpy


def main(topic: str, at_least: int, settle_s: float, *others: str) -> int:
    rclpy.init()
    node = rclpy.create_node('subscribers_probe')
    deadline = time.monotonic() + 60.0
    while len(node.get_subscriptions_info_by_topic(topic)) < at_least:
        if time.monotonic() > deadline:
            print(f'timed out after 60 s waiting for {at_least} subscriptions to {topic}', flush=True)
            return 1
        time.sleep(0.1)
    time.sleep(settle_s)
    names = sorted(i.node_name for i in node.get_subscriptions_info_by_topic(topic))
    print('SUBSCRIBERS ' + json.dumps(names), flush=True)
    for other in others:
        names = sorted(i.node_name for i in node.get_subscriptions_info_by_topic(other))
        print(f'SUBSCRIBERS_OF {other} ' + json.dumps(names), flush=True)
    node.destroy_node()
    rclpy.shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1], int(sys.argv[2]), float(sys.argv[3]), *sys.argv[4:]))
