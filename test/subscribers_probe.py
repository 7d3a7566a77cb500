"""TEST-ONLY: ``subscribers_probe.py SETTLE_S TOPIC=MIN [TOPIC=MIN ...]``: once every TOPIC has at
least MIN subscriptions, wait SETTLE_S and print, for each TOPIC in order, the names of the nodes
subscribed to it as one line (``SUBSCRIBERS_OF <topic> [...]``, JSON). Gives up after 60 s,
naming what it still waited for."""
import json
import sys
import time

import rclpy

DEADLINE_S = 60.0


def main(settle_s: float, *wanted: str) -> int:
    minimum = {topic: int(n) for topic, n in (w.rsplit('=', 1) for w in wanted)}
    rclpy.init()
    node = rclpy.create_node('subscribers_probe')
    deadline = time.monotonic() + DEADLINE_S

    def short() -> dict:
        return {t: n for t, n in minimum.items() if len(node.get_subscriptions_info_by_topic(t)) < n}
    while short():
        if time.monotonic() > deadline:
            print(f'timed out after {DEADLINE_S} s waiting for subscriptions (topic: at least) {short()}',
                  flush=True)
            return 1
        time.sleep(0.1)
    time.sleep(settle_s)
    for topic in minimum:
        names = sorted(i.node_name for i in node.get_subscriptions_info_by_topic(topic))
        print(f'SUBSCRIBERS_OF {topic} ' + json.dumps(names), flush=True)
    node.destroy_node()
    rclpy.shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main(float(sys.argv[1]), *sys.argv[2:]))
