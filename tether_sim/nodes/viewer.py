"""Viewer node: every topic of the run served to Foxglove over its WebSocket protocol.

Finds topics by polling the graph, as the recorder does, and advertises each one with its
ros2msg schema; it reads a topic only while a Foxglove client subscribes to it (as
foxglove_bridge does), so an unwatched viewer costs the run nothing and the simulator's views
stay unpublished. It also serves the 3-D scene and plot values (``tether_sim.view``), built
from the run's snapshot topics, and the sim time (docs/live_view.md): those it reads while any
client subscribes to anything. A topic the simulator also publishes throttled (``topics.throttled``:
the views steps' messages only, the same bytes; every per-step topic of a run, the controllers'
commands included) it reads from that copy and serves under the topic's own name, so a watched
run pays no delivery per step to the viewer.

It never holds a run back: its subscriptions are best effort with a history of one message
(the contract's latched topics: reliable, transient local, so a late viewer still gets the
description and /tf_static), so the simulator's writes never wait for it; it wakes ``max_rate``
times per wall second and forwards the newest message of each publisher. /clock is served from
the steps' stamps it reads anyway (the same bytes the simulator publishes), not read: one DDS
delivery per step fewer. What it skipped is counted from the gaps in the publication sequence
numbers (for a throttled copy, in the steps' stamps); each client's outbox is bounded
(``backlog``). So a lockstep run with a viewer and any client equals the run without (tested),
and a client that stops reading costs memory up to its outbox only.

Parameters: ``host`` (default 127.0.0.1: loopback only), ``port`` (8765), ``max_rate`` (Hz,
30), ``backlog`` (messages per client, 1024), ``nice`` (the CPU priority it lowers itself by,
10; 0 keeps the launcher's). A port already taken is an error naming it
(exit 1). At exit (SIGINT/SIGTERM) it prints ``VIEWER_SUMMARY {topic: {forwarded, dropped}}``.
"""
from __future__ import annotations

import json
import sys
import time

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from std_msgs.msg import String

from tether_msgs_py import cdr, tap, topics
from tether_msgs_py.description import Description
from tether_sim.nodes import published_counts, qos
from tether_sim.console import EXIT_OK
from tether_sim.nodes.priority import lower_process_priority
from tether_sim.nodes.runtime import OwnClock, Waiter, make_node, node_main
from tether_sim.recording import msg_definitions
from tether_sim.recording.writer import leading_stamp_ns
from tether_sim.view.server import (DEFAULT_BACKLOG, DEFAULT_HOST, DEFAULT_MAX_RATE, DEFAULT_PORT, ViewError,
                                    ViewServer)

NODE_NAME = 'viewer'
DISCOVERY_PERIOD_S = 0.5   # wall s between graph polls and subscription updates
READY_LINE = 'VIEWER serving'
# CPU priority the viewer drops to (nice increment). It never holds a run back by protocol (best
# effort, newest only); this keeps its Python off the cores the lockstep exchange needs
# (measured on 2 cores: a stalled client on every channel cost the run 15-19% at 0, 11-13% at 10).
DEFAULT_NICE = 10

NEWEST = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1, reliability=ReliabilityPolicy.BEST_EFFORT,
                    durability=DurabilityPolicy.VOLATILE)
# The scene of a rigid body needs the four parts of one step: enough history to complete one.
STEP_PARTS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=100, reliability=ReliabilityPolicy.BEST_EFFORT,
                        durability=DurabilityPolicy.VOLATILE)


# Topics published once or on change, transient local, which a late reader must still get:
# read reliably. Endpoint discovery does not tell a latched topic from a transient-local stream
# (it carries no history depth), and a reliable reader of a stream could make its writer wait.
LATCHED_TOPICS = frozenset({topics.DESCRIPTION, topics.STATUS, topics.LOCKSTEP_READY, topics.TF_STATIC,
                            published_counts.TOPIC})


def reader_qos(topic: str) -> QoSProfile:
    """Latched topics like a latched reader; anything else best effort, newest only, which no
    writer ever waits for."""
    return qos.LATCHED_READER if topic in LATCHED_TOPICS else NEWEST


class Viewer:
    def __init__(self):
        self.node = make_node(NODE_NAME, use_sim_time=True)
        p = self.node.declare_parameter
        host, port = p('host', DEFAULT_HOST).value, p('port', DEFAULT_PORT).value
        nice = p('nice', DEFAULT_NICE).value
        if not isinstance(nice, int) or not 0 <= nice <= 19:
            self.node.destroy_node()
            raise SystemExit(f'error: viewer: parameter nice: {nice!r}; allowed: a whole number 0-19')
        lower_process_priority(nice)   # a tool: on a machine the run fills, the lockstep processes come first
        try:
            self.view = ViewServer(host, port, max_rate=p('max_rate', DEFAULT_MAX_RATE).value,
                                   backlog=p('backlog', DEFAULT_BACKLOG).value)
        except (ViewError, ValueError) as err:   # a node that cannot start says why in one line
            self.node.destroy_node()
            raise SystemExit(f'error: viewer: {err}') from None
        self._types: dict[str, str] = {}
        self._skipped: set[str] = set()
        self._subscriptions: dict[str, tuple] = {}     # forwarded topic -> (topic read, its subscription)
        self._sequence: dict[tuple, int] = {}          # (topic, publisher gid) -> last sequence number
        self._steps: dict[str, tuple] = {}             # scene topic -> (topic read, its subscription)
        self._last_copy_ns: dict[str, int] = {}        # topic -> stamp of its last throttled copy
        self._forwarded: set[str] = set()              # topics clients subscribe to
        # Sim time from the steps' stamps, as the followers keep it (runtime.OwnClock): no
        # /clock reader, one DDS delivery less per step for the simulator.
        self.clock, self._clock_ns, self._clock_offered = OwnClock(self.node), 0, 0
        self._next_discovery = 0.0
        self.node.create_subscription(String, topics.DESCRIPTION, self._on_description, qos.LATCHED_READER)
        self.waiter = Waiter(self.node)

    def _on_description(self, msg: String) -> None:
        description = Description.from_msg(msg)
        if description == self.view.description:
            return
        self.view.set_description(description)
        self._read_steps(False)   # a new run on this graph: its steps are read from the next discovery on
        self._next_discovery = 0.0

    def _read_steps(self, wanted: bool) -> None:
        """Read the scene's topics (one reader per topic, also the one that forwards it) while any
        client subscribes to anything (they carry the scene and the sim time every channel is
        stamped with), else not at all. Each is read from its throttled copy where the simulator
        publishes one (topics.throttled: only the views steps), else itself (a replay): every
        reader of a per-step topic costs the simulator a delivery per step (measured: reading
        them with no client connected cost the run 13%)."""
        types = self.view.snapshot_topics if wanted else {}
        feeds = {topic: self._feed(topic) for topic in types}
        if feeds == {topic: feed for topic, (feed, _) in self._steps.items()}:
            return
        for topic, (_, sub) in self._steps.items():
            self.node.destroy_subscription(sub)
            self._last_copy_ns.pop(topic, None)
        self._steps = {}
        for topic, feed in feeds.items():
            if topic in self._subscriptions:
                self._stop_forwarding(topic)
            self._steps[topic] = (feed, self.node.create_subscription(
                types[topic], feed, lambda data, info, t=topic, f=feed: self._on_step(t, f != t, data, info),
                NEWEST if len(feeds) == 1 else STEP_PARTS, raw=True))

    def _feed(self, topic: str) -> str:
        """The topic to read for ``topic``: its throttled copy where the simulator publishes one."""
        copy = topics.throttled(topic)
        return copy if self.node.count_publishers(copy) else topic

    def _on_step(self, topic: str, throttled: bool, data: bytes, info: dict) -> None:
        """A scene topic's message: the scene's input, the node's clock, and forwarded while a
        client subscribes to it. The steps a throttled copy left out count as dropped."""
        ns = leading_stamp_ns(data)
        if ns is not None and ns > self._clock_ns:
            self._clock_ns = ns
            self.clock.set(ns)
        self.view.state(topic, data)
        if topic in self._forwarded:
            (self._on_copy if throttled else self._on_message)(topic, data, info)

    def _on_copy(self, topic: str, data: bytes, info: dict) -> None:
        """A throttled copy's message, forwarded under its topic's name; the steps the copy left
        out (from the gap in the steps' stamps) count as dropped."""
        ns, last = leading_stamp_ns(data), self._last_copy_ns.get(topic)
        if ns is not None and last is not None and ns > last:
            self.view.lost(topic, round((ns - last) / (self.view.description.control_dt * 1e9)) - 1)
        self._last_copy_ns[topic] = ns
        self.view.offer(topic, data, self._clock_ns, source=bytes(info['publisher_gid']['data']))

    def _on_message(self, topic: str, data: bytes, info: dict) -> None:
        gid = bytes(info['publisher_gid']['data'])
        seq = info['publication_sequence_number']
        last = self._sequence.get((topic, gid))
        if last is not None and seq > last + 1:
            self.view.lost(topic, seq - last - 1)
        self._sequence[(topic, gid)] = seq
        self.view.offer(topic, data, self._clock_ns, source=gid)

    def _offer_clock(self) -> None:
        """/clock as the simulator publishes it for the newest step (the same CDR bytes), from
        that step's stamp: reading /clock itself would add a DDS delivery per step to the
        simulator's load for a channel the client sees at screen rate anyway."""
        if topics.CLOCK in self._forwarded and self._clock_ns > self._clock_offered:
            self._clock_offered = self._clock_ns
            self.view.offer(topics.CLOCK, cdr.clock(self._clock_ns), self._clock_ns, source=NODE_NAME)

    def discover(self) -> None:
        """Advertise new topics; read those clients subscribe to, stop reading the others."""
        for topic, types in self.node.get_topic_names_and_types():
            if topic in self._types or topic in self._skipped or not self.node.count_publishers(topic) \
                    or topics.is_throttled(topic) or topic == tap.TOPIC:
                # only this node subscribes to it (not yet one of the run), a copy it reads for the
                # scene, or the recorders' batches of the run's own topics (tether_msgs_py.tap)
                continue
            try:
                self.view.advertise(topic, types[0], msg_definitions.full_text(types[0]))
            except msg_definitions.MessageDefinitionNotFound as err:
                self._skipped.add(topic)
                self.node.get_logger().warning(f'not serving {topic}: {err}')
                continue
            self._types[topic] = types[0]
        wanted = self.view.wanted()
        for topic in wanted - self._forwarded:   # count gaps from the first message it forwards
            self._sequence = {k: n for k, n in self._sequence.items() if k[0] != topic}
        self._forwarded = wanted
        self._read_steps(bool(self.view.subscriptions.topics()))
        for topic, (feed, _) in list(self._subscriptions.items()):
            if topic not in wanted or self._feed(topic) != feed:   # e.g. its copy appeared with a simulator
                self._stop_forwarding(topic)
        for topic in wanted - set(self._subscriptions) - set(self._steps) - {topics.CLOCK}:
            feed = self._feed(topic)
            forward = self._on_copy if feed != topic else self._on_message
            self._subscriptions[topic] = (feed, self.node.create_subscription(
                msg_definitions.message_class(self._types[topic]), feed,
                lambda data, info, t=topic, f=forward: f(t, data, info), reader_qos(topic), raw=True))

    def _stop_forwarding(self, topic: str) -> None:
        self.node.destroy_subscription(self._subscriptions.pop(topic)[1])
        self._last_copy_ns.pop(topic, None)

    def run(self) -> int:
        print(f'{READY_LINE} ws://{self.view.host}:{self.view.port} (Foxglove: Open connection)', flush=True)
        try:
            while True:
                time.sleep(max(0.0, self.view.next_flush - time.monotonic()))
                self.waiter.spin_once(0.0)   # takes everything queued meanwhile
                now = time.monotonic()
                if now >= self._next_discovery:
                    self._next_discovery = now + DISCOVERY_PERIOD_S
                    self.discover()
                self._offer_clock()
                self.view.flush(now)
        finally:
            print('VIEWER_SUMMARY ' + json.dumps(self.view.stats()), flush=True)
            self.view.stop()
        return EXIT_OK


def main(args=None) -> int:
    return node_main(Viewer, args)


if __name__ == '__main__':
    sys.exit(main())
