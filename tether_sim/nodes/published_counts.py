"""Per-topic counts of what a node published, declared to the recorder so it can report losses.

A recorder only sees what reached it; what was published is known only to the publishers.
Each publishing node that wants its topics checked keeps a :class:`PublishedCounter`, sends
messages through it and calls :meth:`PublishedCounter.declare` (at least once, after its last
message). The declaration is a diagnostic_msgs/DiagnosticArray on ``/recorder/published_counts``
with one status named after the node whose values are (topic, cumulative count). It is
reliable and transient-local, so a recorder that joins late still receives the last one.
"""
from __future__ import annotations

import time
from collections import Counter

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.duration import Duration
from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

from tether_msgs_py.lockstep import LockstepError
from tether_msgs_py.topics import is_throttled

RCLError = _rclpy.RCLError
BLOCKED_LIMIT_S = 30.0
SETTLE_S = 10.0   # wall seconds a finishing node waits for a recorder to match and acknowledge its topics

TOPIC = '/recorder/published_counts'
QOS = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                 durability=DurabilityPolicy.TRANSIENT_LOCAL)


class PublishedCounter:
    def __init__(self, node):
        self._node = node
        self._counts: Counter = Counter()   # by publisher: its topic_name is a call into rcl
        self._publisher = node.create_publisher(DiagnosticArray, TOPIC, QOS)

    def publish(self, publisher, message) -> None:
        """Publish ``message`` and count it against the publisher's topic.

        A reliable write fails once Fast DDS has blocked ``max_blocking_time`` (100 ms) on a
        history full of samples some subscriber has not acknowledged, i.e. a reader that does
        not keep up (a recorder on a busy machine). Trying again is the backpressure that keeps
        every reader lossless: the run slows to the slowest reader's pace, up to BLOCKED_LIMIT_S.
        """
        blocked_since = None
        while True:
            try:
                publisher.publish(message)
                break
            except RCLError:
                if not self._node.context.ok():
                    raise
                now = time.monotonic()
                blocked_since = blocked_since or now
                if now - blocked_since > BLOCKED_LIMIT_S:
                    raise LockstepError(f'publishing on {publisher.topic_name} blocked for {BLOCKED_LIMIT_S} s: '
                                        f'a reliable subscriber has stopped taking messages') from None
        self._counts[publisher] += 1

    def count(self, publisher) -> None:
        """Count a message on ``publisher``'s topic that went to the recorders' tap only
        (a view no DDS reader asked for, tether_msgs_py.tap)."""
        self._counts[publisher] += 1

    def declare(self) -> None:
        status = DiagnosticStatus(
            level=DiagnosticStatus.OK, name=self._node.get_fully_qualified_name(),
            message='published message counts',
            values=[KeyValue(key=topic, value=str(n)) for topic, n in sorted(
                (p.topic_name, n) for p, n in self._counts.items())])
        array = DiagnosticArray(status=[status])
        array.header.stamp = self._node.get_clock().now().to_msg()
        self._publisher.publish(array)

    def finish(self, recorders: int, tapped=frozenset(), timeout_s: float = SETTLE_S) -> list[str]:
        """The last declaration, then, before the node exits (and its transient-local history
        with it): wait until every topic it published has ``recorders`` subscribers and each
        has acknowledged all of it. A recorder finds topics by polling the graph, so one first
        published at the end (a metric) can still be unmatched (measured under load: 2 of a
        monitor's metric messages lost). Throttled copies, which recorders leave out, and the
        ``tapped`` topics, which reach them through the simulator's tap, need only the
        acknowledgements of whoever reads them. The topics that did not settle in time are
        logged as a warning and returned."""
        self.declare()
        deadline = time.monotonic() + timeout_s
        unsettled = []
        for publisher in (*self._counts, self._publisher):
            topic = publisher.topic_name
            needed = 0 if is_throttled(topic) or topic in tapped else recorders
            while publisher.get_subscription_count() < needed and time.monotonic() < deadline:
                time.sleep(0.02)
            left = Duration(nanoseconds=max(0, int((deadline - time.monotonic()) * 1e9)))
            if publisher.get_subscription_count() < needed or not publisher.wait_for_all_acked(left):
                unsettled.append(topic)
        if unsettled:
            self._node.get_logger().warning(f'not acknowledged by {recorders} recorder(s) before exit: {unsettled}')
        return unsettled

    @property
    def publisher(self):
        """The declaration publisher (e.g. to ``wait_for_all_acked`` before exiting)."""
        return self._publisher


def declared_counts(array: DiagnosticArray) -> dict[str, dict[str, int]]:
    """node name -> {topic: count} from one declaration message."""
    return {status.name: {kv.key: int(kv.value) for kv in status.values}
            for status in array.status}
