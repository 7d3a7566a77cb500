"""A Foxglove WebSocket server (foxglove-sdk) that shows a run: its topics as they are on the
wire, a ready-made 3-D scene, and sim time.

Every topic is a channel with the ``ros2msg`` schema (the full text rosbag2 stores,
``recording.msg_definitions``) and the ``cdr`` bytes exactly as published, so Foxglove decodes
them as it does through foxglove_bridge. Two channels of our own: ``/viewer/scene``
(foxglove.SceneUpdate, ``view.scene``) and ``/viewer/formation`` (JSON, ``scene.formation_plot``).
The server also broadcasts the sim time of the newest message (``Capability.Time``), so panels
follow the simulation clock.

The viewer must never hold a run back and never grow without bound, whatever its clients do:

* ``offer`` keeps only the newest message per (topic, publisher); ``flush`` sends what is kept
  at most ``max_rate`` times per wall second. What was offered and never sent is counted as
  dropped (``stats``), as is what a source says it lost before offering (``lost``).
* Each client has an outbox of ``backlog`` messages in the SDK; when a client does not read,
  the SDK drops its oldest message (logged, throttled, by the SDK; not counted by it).

Nothing here blocks on a client. ``ViewError`` names the address when the port cannot be bound.
"""
from __future__ import annotations

import json
import threading
import time
from collections import Counter

import foxglove
from foxglove import Schema
from foxglove.channels import SceneUpdateChannel
from foxglove.websocket import Capability, ServerListener

from tether_msgs_py import conversions as cv, parts
from tether_msgs_py.description import Description
from tether_msgs_py.transforms import cone_angle
from tether_sim.core.timebase import seconds_to_ns
from tether_sim.recording.writer import leading_stamp_ns
from tether_sim.view.scene import PLOT_SCHEMA, PLOTS, SCENES

SCENE_TOPIC = '/viewer/scene'
PLOT_TOPIC = '/viewer/formation'
PLOT_SCHEMA_NAME = 'tether_testbed/FormationPlot'
DEFAULT_HOST, DEFAULT_PORT = '127.0.0.1', 8765
DEFAULT_MAX_RATE = 30.0    # Hz: a screen needs no more; lockstep makes 1,000+ steps/s
DEFAULT_BACKLOG = 1024     # messages per client outbox (the SDK's default)
HELD_STEPS = 64            # incomplete steps kept for the scene: a step's parts arrive within a few steps


class ViewError(RuntimeError):
    """The server cannot start (e.g. its port is taken)."""


class _Subscriptions(ServerListener):
    """Which channels clients subscribe to (called on the SDK's thread). ``on_playback`` is
    given the SDK's playback requests when the server offers playback control."""

    def __init__(self, on_playback=None):
        self._lock = threading.Lock()
        self._count: Counter = Counter()
        self._on_playback = on_playback

    def on_subscribe(self, client, channel) -> None:
        with self._lock:
            self._count[channel.topic] += 1

    def on_unsubscribe(self, client, channel) -> None:
        with self._lock:
            self._count[channel.topic] -= 1

    def topics(self) -> set[str]:
        with self._lock:
            return {t for t, n in self._count.items() if n > 0}

    def on_playback_control_request(self, request):
        return self._on_playback(request) if self._on_playback else None


class ViewServer:
    def __init__(self, host: str = DEFAULT_HOST, port: int = DEFAULT_PORT, *, max_rate: float = DEFAULT_MAX_RATE,
                 backlog: int = DEFAULT_BACKLOG, name: str = 'tether_testbed', playback_range=None, on_playback=None):
        if not max_rate > 0:
            raise ValueError(f'max_rate must be positive (Hz), not {max_rate}')
        self.period = 1.0 / max_rate
        self.context = foxglove.Context()
        self.subscriptions = _Subscriptions(on_playback)
        capabilities = [Capability.Time] + ([Capability.PlaybackControl] if playback_range else [])
        try:
            self.server = foxglove.start_server(
                name=name, host=host, port=port, capabilities=capabilities, server_listener=self.subscriptions,
                context=self.context, message_backlog_size=backlog, playback_time_range=playback_range)
        except RuntimeError as err:
            raise ViewError(f'cannot serve Foxglove on {host}:{port}: {err}') from None
        self.host, self.port = host, self.server.port
        self._channels: dict[str, foxglove.Channel] = {}
        self._pending: dict[tuple, tuple[str, bytes, int]] = {}   # (topic, source) -> newest offer
        self.forwarded: Counter = Counter()
        self.dropped: Counter = Counter()
        self._scene = SceneUpdateChannel(SCENE_TOPIC, context=self.context)
        self._plot = foxglove.Channel(PLOT_TOPIC, message_encoding='json', context=self.context, schema=Schema(
            name=PLOT_SCHEMA_NAME, encoding='jsonschema', data=json.dumps(PLOT_SCHEMA).encode()))
        self.description: Description | None = None
        self._beta0 = None
        self._snapshot_types: dict = {}
        self._held: dict[int, dict[str, bytes]] = {}   # stamp ns -> parts of a step not complete yet
        self._complete: dict[str, bytes] | None = None  # newest complete step's parts, decoded at the next flush
        self._time_ns: int | None = None
        self._next_flush = 0.0

    # ---- what there is to show -------------------------------------------------------------

    def advertise(self, topic: str, type_name: str, schema_text: str) -> None:
        """A channel for a topic of the run (its full ros2msg text), once."""
        if topic not in self._channels:
            self._channels[topic] = foxglove.Channel(
                topic, message_encoding='cdr', context=self.context,
                schema=Schema(name=type_name, encoding='ros2msg', data=schema_text.encode()))

    @property
    def topics(self) -> set[str]:
        return set(self._channels)

    def wanted(self) -> set[str]:
        """Topics of the run some client subscribes to (only those need reading)."""
        return self.subscriptions.topics() & set(self._channels)

    def set_description(self, description: Description) -> None:
        self.description, self._beta0 = description, cone_angle(description) or 0.0
        wire = cv.wire_for(description.kind)
        self._snapshot_types = wire.scene_types(description)
        self._held, self._complete = {}, None

    @property
    def snapshot_topics(self) -> dict:
        """{topic: type} the scene is built from, a follower's: the snapshot's and its shape's (a
        lumped tether's beads) (empty until the description is known)."""
        return dict(self._snapshot_types)

    # ---- messages --------------------------------------------------------------------------

    def offer(self, topic: str, data: bytes, log_ns: int, source=None) -> None:
        """The newest message of ``topic`` from ``source`` (a publisher); an older one not yet
        sent is dropped."""
        key = (topic, source)
        if key in self._pending:
            self.dropped[topic] += 1
        self._pending[key] = (topic, data, log_ns)
        self._time_ns = log_ns if self._time_ns is None else max(self._time_ns, log_ns)

    def lost(self, topic: str, n: int) -> None:
        """Messages a source knows it missed (e.g. gaps in publication sequence numbers)."""
        self.dropped[topic] += n

    def state(self, topic: str, data: bytes) -> None:
        """A message of a snapshot topic, for the scene. Parts are grouped by the stamp they start
        with (DDS orders them per topic only) and kept as bytes: only the newest complete step
        is decoded, at the next flush. Completing a step drops the steps before it; at most
        ``HELD_STEPS`` incomplete ones are kept (a part lost on the way never completes its step)."""
        if topic not in self._snapshot_types or (ns := leading_stamp_ns(data)) is None:
            return
        step = self._held.setdefault(ns, {})
        step[topic] = data
        if len(step) == len(self._snapshot_types):
            self._complete = self._held.pop(ns)
            self._held = {k: v for k, v in self._held.items() if k > ns}
        elif len(self._held) > HELD_STEPS:
            del self._held[min(self._held)]

    def _decode(self, step: dict[str, bytes]):
        try:
            return cv.wire_for(self.description.kind).snapshot_from_parts(
                self.description, {t: parts.decode(self._snapshot_types[t], d) for t, d in step.items()})
        except parts.MalformedMessage:
            return None

    @property
    def next_flush(self) -> float:
        """Wall time (time.monotonic) from which ``flush`` sends again."""
        return self._next_flush

    def flush(self, now: float | None = None) -> bool:
        """Send what is kept, the scene and the time, if ``period`` has passed since the last
        time (wall clock); True if it did."""
        now = time.monotonic() if now is None else now
        if now < self._next_flush:
            return False
        self._next_flush = now + self.period
        for topic, data, log_ns in self._pending.values():
            self._channels[topic].log(data, log_time=log_ns)
            self.forwarded[topic] += 1
        self._pending.clear()
        step, self._complete = self._complete, None
        kind = self.description.kind if self.description is not None else None
        scene, plot = self._scene.has_sinks(), kind in PLOTS and self._plot.has_sinks()
        if step is not None and (scene or plot) and (snap := self._decode(step)) is not None:
            ns = seconds_to_ns(snap.t)
            if scene:
                self._scene.log(SCENES[kind](snap, self._beta0), log_time=ns)
            if plot:
                self._plot.log(json.dumps(PLOTS[kind](snap, self._beta0)).encode(), log_time=ns)
        if self._time_ns is not None:
            self.server.broadcast_time(self._time_ns)
        return True

    def reset_time(self) -> None:
        """Forget kept messages and steps (a seek in playback)."""
        self._pending.clear()
        self._held, self._complete, self._time_ns = {}, None, None

    def stats(self) -> dict:
        return {t: {'forwarded': self.forwarded[t], 'dropped': self.dropped[t]}
                for t in sorted(set(self.forwarded) | set(self.dropped))}

    def stop(self) -> None:
        self.server.stop()
