"""Recorder node: every topic of the graph, as serialized CDR, into one MCAP file.

Topics are found by polling the graph (so ones that appear later are recorded too) and
subscribed raw, with reliability and durability adapted to what the publishers offer, as
rosbag2 does. Throttled copies (``topics.throttled``: the simulator's per-step topics, commands
included, again on views steps only, for the viewer) are left out and listed as excluded: the
recording holds each of those messages under the topic itself. log_time is the sim time when the message
is taken: the last /clock tick the recorder has taken (what a use_sim_time node clock reads,
without its subscription and a clock read per message, which cost 7.5 us each).

With ``tap`` (how ``tether launch --record`` starts it, for a simulator started with
``recorders``), the simulator's per-step topics and the commands it takes come from its tap
instead (tether_msgs_py.tap), each entry written under its own topic with the entry's log time:
the recorder then reads none of them over DDS, so it adds no delivery to the lockstep path. It
subscribes to nothing but the simulator's description until that names the tapped topics, so
that no message is recorded twice.

Parameters: ``output`` (MCAP path, required), ``scenario`` (the resolved scenario as JSON/YAML
text, stored in the metadata record), ``chunk_size`` (bytes before compression),
``max_chunk_age`` (wall seconds after which a partly filled chunk is written anyway, so slow
runs are crash safe too), ``report`` (JSON path; default ``<output>.counts.json``), ``tap``
(bool, default false: take the simulator's tap).

SIGINT and SIGTERM: stop taking new work, drain what has arrived, finish the file (summary,
indexes), write the report, exit 0; only then does the exit watchdog's deadline run
(nodes/exit_watchdog.py), so a shutdown that hangs never cuts the recording. A write error
(e.g. disk full) stops the recording with a message; what was written stays readable, and the
exit status is 1.
"""
from __future__ import annotations

import json
import signal
import sys
import time
from typing import NoReturn

import rclpy
from diagnostic_msgs.msg import DiagnosticArray
from rclpy.serialization import deserialize_message
from std_msgs.msg import String, UInt8MultiArray
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.qos import (DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy)
from rclpy.signals import SignalHandlerOptions

from tether_msgs_py import tap as recording_tap
from tether_msgs_py.topics import DESCRIPTION, is_throttled
from tether_sim.nodes import published_counts, qos
from tether_sim.nodes.launcher_death import follow_launcher
from tether_sim.nodes.dds_profile import use_in_this_process
from tether_sim.nodes.exit_watchdog import ExitWatchdog
from tether_sim.nodes.runtime import CLOCK_TOPIC, FOLLOWER_BATCH_S, Waiter, shutdown
from tether_sim.recording import msg_definitions, qos_yaml
from tether_sim.recording.metadata import METADATA_NAME, recording_metadata
from tether_sim.recording.writer import DEFAULT_CHUNK_SIZE, RecordingWriter, leading_stamp_ns

DISCOVERY_PERIOD_S = 0.1  # wall seconds between graph polls
_IDLE_SPINS_TO_DRAIN = 3


def request_qos(endpoints) -> QoSProfile:
    """A subscription QoS that matches every publisher (rosbag2's adapt_request_to_offers).

    KEEP_ALL, so a slow recorder applies back-pressure to reliable publishers instead of
    overwriting messages it has not taken yet.
    """
    offers = [e.qos_profile for e in endpoints]
    reliable = all(q.reliability == ReliabilityPolicy.RELIABLE for q in offers)
    latched = all(q.durability == DurabilityPolicy.TRANSIENT_LOCAL for q in offers)
    return QoSProfile(
        history=HistoryPolicy.KEEP_ALL,
        reliability=ReliabilityPolicy.RELIABLE if reliable else ReliabilityPolicy.BEST_EFFORT,
        durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE)


class Recorder(Node):
    def __init__(self):
        super().__init__('recorder')
        self.output = self.declare_parameter('output', '').value
        if not self.output:
            raise ValueError('parameter "output" (the MCAP path) is required')
        scenario = self.declare_parameter('scenario', '{}').value
        chunk_size = self.declare_parameter('chunk_size', DEFAULT_CHUNK_SIZE).value
        self._max_chunk_age = self.declare_parameter('max_chunk_age', 2.0).value
        tap = self.declare_parameter('tap', False).value
        self.report_path = (self.declare_parameter('report', '').value
                            or f'{self.output}.counts.json')
        self._writer = RecordingWriter(self.output, chunk_size=chunk_size,
                                       metadata={METADATA_NAME: recording_metadata(scenario)})
        self.failure: str | None = None
        self._channels: dict[str, int] = {}
        self._types: dict[str, str] = {}
        self._recorded: dict[str, int] = {}
        self._skipped: dict[str, str] = {}
        self._excluded: set[str] = set()   # copies of recorded topics (topics.throttled), the tap
        # topic -> type of what the simulator's tap brings; None until its description says
        self._tapped: dict[str, str] | None = None if tap else {}
        # Tap batches taken and not written yet: written after the spin that took them, so a
        # message taken over DDS in the same spin is stamped with the sim time before them, never
        # with a step the run had not reached when it was published; and kept until the
        # description names the tapped topics.
        self._batches: list[bytes] = []
        self._declared: dict[str, dict[str, int]] = {}
        self._next_discovery = 0.0
        self._sim_ns = 0   # the last /clock tick taken: log_time of what is taken next
        self._last_flush = time.monotonic()
        self.create_subscription(DiagnosticArray, published_counts.TOPIC, self._on_declaration,
                                 QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE,
                                            durability=DurabilityPolicy.TRANSIENT_LOCAL))
        if tap:
            self._excluded.add(recording_tap.TOPIC)
            self.create_subscription(UInt8MultiArray, recording_tap.TOPIC, self._on_tap, qos.TAP, raw=True)

    @property
    def messages_recorded(self) -> int:
        return sum(self._recorded.values())

    # -- topics --------------------------------------------------------------------------

    def discover(self) -> None:
        for topic, types in self.get_topic_names_and_types():
            if topic in self._channels or topic in self._skipped or topic in self._excluded:
                continue
            if is_throttled(topic):
                self._excluded.add(topic)
                continue
            if self._tapped is None and topic != DESCRIPTION:
                continue   # it may be tapped: the description says
            publishers = self.get_publishers_info_by_topic(topic)
            if publishers:  # QoS can only be adapted to offers that exist
                self._subscribe(topic, types, publishers)

    def _subscribe(self, topic: str, types: list[str], publishers) -> None:
        type_name = types[0]
        if len(types) > 1:
            self.get_logger().warning(f'{topic} has several types {types}; recording {type_name}')
        channel = self._add_channel(topic, type_name, publishers)
        if channel is not None and topic not in self._tapped_topics():
            self.create_subscription(
                msg_definitions.message_class(type_name), topic,
                lambda data, t=topic, c=channel: self._on_message(t, c, data), request_qos(publishers), raw=True)

    def _add_channel(self, topic: str, type_name: str, publishers) -> int | None:
        """The topic's channel (its QoS and type hash those of the publishers known so far), or
        None when its type has no definition here or the file cannot be written."""
        try:
            msg_definitions.message_class(type_name)
            channel = self._writer.add_channel(
                topic, type_name, qos_yaml.dump([p.qos_profile for p in publishers]),
                str(publishers[0].topic_type_hash) if publishers else '')
        except msg_definitions.MessageDefinitionNotFound as exc:
            self._skipped[topic] = str(exc)
            self.get_logger().error(f'not recording {topic}: {exc}')
            return None
        except OSError as exc:
            self._fail(exc)
            return None
        self._channels[topic] = channel
        self._types[topic] = type_name
        self._recorded[topic] = 0
        return channel

    def _tapped_topics(self) -> dict[str, str]:
        return self._tapped or {}

    def _tap_channel(self, topic: str) -> int | None:
        type_name = self._tapped_topics().get(topic)
        if type_name is None:
            self._skipped[topic] = "in the simulator's tap but not named in its description"
            self.get_logger().error(f'not recording {topic}: {self._skipped[topic]}')
            return None
        return self._add_channel(topic, type_name, self.get_publishers_info_by_topic(topic))

    # -- callbacks -----------------------------------------------------------------------

    def _on_message(self, topic: str, channel: int, data: bytes) -> None:
        if self.failure is not None:
            return
        if topic == CLOCK_TOPIC:
            self._sim_ns = leading_stamp_ns(data) or 0
        self._write(topic, channel, data, self._sim_ns)
        if topic == DESCRIPTION and self._tapped is None:
            self._tapped = json.loads(deserialize_message(data, String).data).get('tapped', {})

    def _write(self, topic: str, channel: int, data: bytes, log_ns: int) -> None:
        try:
            self._writer.write(channel, data, log_ns)
        except OSError as exc:
            self._fail(exc)
            return
        self._recorded[topic] += 1

    def _on_tap(self, data: bytes) -> None:
        self._batches.append(data)

    def write_batches(self) -> None:
        """The tap's batches taken so far (once the description is known): each entry under its
        own topic, at its log time."""
        if self._tapped is None:
            return
        batches, self._batches = self._batches, []
        for batch in batches:
            self._write_batch(batch)

    def _write_batch(self, data: bytes) -> None:
        if self.failure is not None:
            return
        try:
            for topic, log_ns, message in recording_tap.entries(data):
                channel = self._channels.get(topic)
                if channel is None and topic not in self._skipped:
                    channel = self._tap_channel(topic)
                if self.failure is not None:
                    return
                if channel is not None:
                    self._sim_ns = max(self._sim_ns, log_ns)
                    self._write(topic, channel, message, log_ns)
        except recording_tap.MalformedBatch as exc:
            self.get_logger().error(f'dropped the rest of a tap batch: {exc}')

    def _on_declaration(self, array: DiagnosticArray) -> None:
        self._declared.update(published_counts.declared_counts(array))

    def _fail(self, exc: OSError) -> None:
        self.failure = f'writing {self.output} failed: {exc.strerror or exc}'
        self.get_logger().error(f'{self.failure}; recording stopped, what was written is readable')

    # -- running -------------------------------------------------------------------------

    def housekeeping(self) -> None:
        now = time.monotonic()
        if now >= self._next_discovery:
            self._next_discovery = now + DISCOVERY_PERIOD_S
            self.discover()
        if self.failure is None and now - self._last_flush >= self._max_chunk_age:
            self._last_flush = now
            try:
                self._writer.flush()
            except OSError as exc:
                self._fail(exc)

    def drain(self, waiter: Waiter) -> None:
        """Take what has already arrived; done after a few spins that recorded nothing."""
        idle = 0
        while idle < _IDLE_SPINS_TO_DRAIN and self.failure is None:
            before = self.messages_recorded
            waiter.spin_once(0.05)
            self.write_batches()
            idle = idle + 1 if self.messages_recorded == before else 0

    def finish(self) -> dict:
        """Close the file and return the report (also written as JSON)."""
        try:
            self._writer.close()
        except OSError as exc:
            self._fail(exc)
        published: dict[str, int] = {}
        for counts in self._declared.values():
            for topic, n in counts.items():
                if topic not in self._excluded and not is_throttled(topic):
                    published[topic] = published.get(topic, 0) + n
        topics = {topic: {'type': self._types.get(topic, ''),
                          'recorded': self._recorded.get(topic, 0),
                          'published': published.get(topic)}
                  for topic in sorted(set(self._recorded) | set(published))}
        report = {
            'output': self.output,
            'finished': self.failure is None,
            'error': self.failure,
            'topics': topics,
            'lost': {t: c['published'] - c['recorded'] for t, c in topics.items()
                     if c['published'] is not None and c['published'] != c['recorded']},
            'skipped': self._skipped,
            'excluded': sorted(self._excluded),
        }
        with open(self.report_path, 'w') as stream:
            json.dump(report, stream, indent=2)
        return report


def format_report(report: dict) -> str:
    lines = [f'recording {report["output"]}: '
             + ('finished' if report['finished'] else f'NOT finished: {report["error"]}')]
    for topic, c in report['topics'].items():
        published = '?' if c['published'] is None else c['published']
        lines.append(f'  {topic:<40} recorded {c["recorded"]:>8}  published {published:>8}')
    lines += [f'  LOST {n} messages on {t}' for t, n in report['lost'].items()]
    lines += [f'  skipped {t}: {why}' for t, why in report['skipped'].items()]
    if report['excluded']:
        lines.append(f'  excluded (copies of recorded topics): {", ".join(report["excluded"])}')
    return '\n'.join(lines)


def recorder_arguments(output: str, scenario: dict | None = None, **parameters) -> list[str]:
    """``--ros-args`` for this node (e.g. for ``tether launch --record``).

    Parameter values are parsed as YAML, so the scenario JSON goes in as a single-quoted
    YAML string, or it would be read as a mapping and rejected.
    """
    values = {'output': str(output), **parameters}
    if scenario is not None:
        values['scenario'] = json.dumps(scenario)
    args = ['--ros-args']
    for name, value in values.items():
        text = "'" + value.replace("'", "''") + "'" if isinstance(value, str) else str(value)
        args += ['-p', f'{name}:={text}']
    return args


class _StopRequest:
    """SIGINT/SIGTERM set a flag, so the loop stops between messages, never inside a write."""

    def __init__(self):
        self.requested = False
        for signum in (signal.SIGINT, signal.SIGTERM):
            signal.signal(signum, self._request)

    def _request(self, signum, frame) -> None:
        self.requested = True


def main(args=None) -> NoReturn:
    """Record until SIGINT/SIGTERM, finish the file and the report, then exit (0 when the file
    was finished). Only then does the ExitWatchdog's deadline apply: it never cuts the data."""
    stop = _StopRequest()
    follow_launcher()   # after: its SIGTERM, if the launcher is already gone, must find the handler
    use_in_this_process()
    watchdog = ExitWatchdog()
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    try:
        node = Recorder()
    except (ValueError, OSError) as exc:
        print(f'recorder: {exc}', file=sys.stderr)
        watchdog.arm(2)
        shutdown(watchdog, None)
        watchdog.exit()
    waiter = Waiter(node)
    try:
        node.get_logger().info(f'recording every topic to {node.output}')
        while not stop.requested and node.failure is None:
            waiter.spin_once(0.05)
            node.write_batches()
            node.housekeeping()
            time.sleep(FOLLOWER_BATCH_S)   # then the Waiter takes every queued message
        node.drain(waiter)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        report = node.finish()
        print(format_report(report), flush=True)
    watchdog.arm(0 if report['finished'] else 1)
    shutdown(watchdog, node)
    watchdog.exit()


if __name__ == '__main__':
    sys.exit(main())
