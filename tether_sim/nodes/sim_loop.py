"""Simulator side of the run: publish each step, gather commands, advance.

Generic over the simulation object, so the core's simulations plug in as they are:
``.snapshot()``, ``.apply(commands)`` with ``commands: dict[controller name, Command]`` and
``.advance() -> snapshot`` (one control interval, commands held), ``.done``, ``.control_dt``
(s), ``.reset()``, ``.applied`` (what the actuators deliver after limits), and optionally
``.sensors`` (``measure(snapshot)``, core.plant: then each step's measured snapshot goes out too,
on the model's measured topic, for the controllers that read it); the model's wire contract
(``ModelWire``) says how each crosses the wire, and the node names to wait for are given to the
loop. What was applied is published stamped with the step it starts from.

Pacing ``lockstep`` waits for every controller's reply to step k before advancing
(deterministic); ``realtime`` advances on the wall clock at ``rate`` x real time with the latest
reply of each controller, counting stale replies and overruns, and timing each reply (from the
step's state going out to the reply for it arriving) and each step's start against the
wall-clock schedule (``SimulatorStats``: p50, p99, max in ms).

Replies that break the contract never stop the run: each kind (stale or early stamp, bytes
that are not the topic's type, a reel command naming unknown tethers, a manifest topic this
scenario has no actuator for) is counted in ``SimulatorStats`` and logged once; what the command
guard does with bad values (NaN, over the limit, negative lengths) it counts itself.
"""
from __future__ import annotations

import time
from collections import deque
from dataclasses import dataclass, field, replace

import numpy as np

from diagnostic_msgs.msg import DiagnosticArray
from rclpy.duration import Duration
from rosgraph_msgs.msg import Clock
from std_msgs.msg import String
from std_srvs.srv import Trigger
from tf2_msgs.msg import TFMessage
from visualization_msgs.msg import MarkerArray

from tether_msgs_py import cdr, conversions as cv, topics, transforms
from tether_sim.core.snapshot import Command
from tether_msgs_py.lockstep import (FAILED, FINISHED, PAUSED, RUNNING, LockstepError, Manifest,
                                     StepCollector, status_message)
from tether_msgs_py.stamps import seconds_to_ns
from tether_sim.nodes import qos
from tether_sim.nodes.background import Background
from tether_sim.nodes.published_counts import PublishedCounter
from tether_sim.nodes.recording_tap import RecordingTap
from tether_sim.recording.msg_definitions import type_name_of
from tether_sim.nodes.runtime import OwnClock, Waiter, subscribe_parts

LOCKSTEP, REALTIME = 'lockstep', 'realtime'
FINAL_ACK_TIMEOUT = Duration(seconds=2.0)   # a dead subscriber must not hold up the exit
PROGRESS_EVERY_S = 2.0
RUN_FINISHED = 'RUN_FINISHED'   # stdout line once the last step is out and the status says so
VIEW_CHECK_S = 0.1   # wall s between looks at who subscribes to the views for tools
# Views drawn in the loop's waits (_draw_while_waiting) may fall this many pieces behind (a
# views step makes three) before the loop draws one without waiting for a reply to be late.
MAX_VIEWS_BEHIND = 6


@dataclass
class SimulatorStats:
    steps: int = 0
    t: float = 0.0
    stale: int = 0         # replies for a step already left behind
    early: int = 0         # replies stamped ahead of the current step
    rejected: int = 0      # replies that did not decode (e.g. unknown tether names)
    malformed: int = 0     # command messages whose bytes are not their topic's type
    unknown_topics: int = 0  # manifest topics with no actuator in this scenario (ignored)
    overruns: int = 0      # realtime: steps that finished after their wall-clock deadline
    held: dict = field(default_factory=dict)  # realtime: steps a controller's reply was not fresh
    wall_s: float = 0.0    # wall time from the first step published to the last
    # realtime, ms: from a step's state going out to each reply for it arriving, and how late
    # each step went out against the wall-clock schedule; percentiles in as_dict
    reply_latency_ms: list = field(default_factory=list)
    step_jitter_ms: list = field(default_factory=list)
    failures: list = field(default_factory=list)   # thruster failures that struck: body, mode, at_s, t

    def as_dict(self) -> dict:
        out = dict(self.__dict__)
        for key in ('reply_latency_ms', 'step_jitter_ms'):
            out[key] = percentiles(out[key])
        return out


def percentiles(values: list) -> dict | None:
    """p50, p99 and max of timing samples (ms), and how many; None without any (lockstep)."""
    if not values:
        return None
    p50, p99 = np.percentile(values, [50, 99])
    return {'p50': float(p50), 'p99': float(p99), 'max': float(max(values)), 'n': len(values)}


class SimulatorLoop:
    def __init__(self, node, sim, wire: cv.ModelWire, controllers=(), *, scenario: dict | None = None,
                 pacing: str = LOCKSTEP,
                 rate: float = 1.0, step_timeout: float = 5.0, startup_timeout: float = 30.0,
                 markers_every: int = 0, start_paused: bool = False, followers: int = 0, recorders: int = 0,
                 view_rate: float = 30.0, views_every: int = 10):
        if pacing not in (LOCKSTEP, REALTIME):
            raise ValueError(f'pacing must be {LOCKSTEP!r} or {REALTIME!r}, not {pacing!r}')
        self.node, self.sim, self.wire, self.pacing, self.rate = node, sim, wire, pacing, rate
        self.step_timeout, self.startup_timeout, self.markers_every = step_timeout, startup_timeout, markers_every
        self.description = replace(
            wire.describe(sim.snapshot(), sim.control_dt, tuple(controllers), scenario), recorders=recorders)
        self.stats = SimulatorStats()
        self.waiter = Waiter(node)
        self.paused, self._single_steps, self._reset_requested = start_paused, 0, False
        self.followers, self.recorders = followers, recorders
        # Views for tools: for a recorder of this run every views_every steps (a step count, so
        # the recording is the same however fast the machine runs; the whole step is in the
        # state every step), else at most view_rate times per wall second (0: every step).
        if recorders and views_every < 1:
            raise ValueError(f'views_every must be a whole number of steps >= 1, not {views_every}')
        self.views_every = views_every if recorders else 0
        self._view_period = 1.0 / view_rate if view_rate > 0 and not recorders else 0.0
        self._views_due, self._views_now = float('-inf'), False
        self._step_ns = 0   # sim time of the step now out: the tap's log time of what goes with it
        self._last_progress = time.monotonic()
        self._warned: set[str] = set()   # fault kinds already logged

        pub = node.create_publisher
        self.counter = PublishedCounter(node)   # lets a recorder check it lost nothing
        self._state_pubs = {t: pub(m, t, qos.STREAM) for t, m in wire.state_types(self.description).items()}
        self._measured_pub = None   # the sensors' snapshot, where the simulation has sensors
        self._measured_view_pubs = {}   # and its views, for the recorders (every step, off the controllers' path)
        if getattr(sim, 'sensors', None) is not None and wire.measured is not None:
            true_topic, measured_topic = wire.measured
            self._measured_pub = pub(wire.snapshot_types(self.description)[true_topic], measured_topic, qos.STREAM)
            self._measured_view_pubs = {t: pub(m, t, qos.STREAM)
                                        for t, m in wire.measured_view_types(self.description).items()}
        self._clock_pub = pub(Clock, topics.CLOCK, qos.CLOCK)
        self.own_clock = OwnClock(node)
        self._status_pub = pub(DiagnosticArray, topics.STATUS, qos.LATCHED)
        self._description_pub = pub(String, topics.DESCRIPTION, qos.LATCHED)
        self._markers_pub = pub(MarkerArray, topics.MARKERS, qos.MARKERS) \
            if markers_every and wire.markers is not None else None
        self._applied_pubs = {t: pub(m, t, qos.STREAM) for t, m in wire.applied_types(self.description).items()}
        self._applied = None   # (thrust or torque, t, views) held for _flush_applied
        followed = wire.followed_types(self.description)
        self._snapshot_topics = frozenset(wire.snapshot_types(self.description))   # the controllers' path
        self._tf_pub = pub(TFMessage, topics.TF, qos.TF)   # a view: eci -> orbit and -> each body
        self._tf_static_pub = pub(TFMessage, topics.TF_STATIC, qos.TF_STATIC)   # orbit -> strobo, once
        beta0 = transforms.cone_angle(self.description)
        self._static_tf = [] if beta0 is None else transforms.static_transforms(beta0)
        # Every topic a step goes out on again, throttled to the views steps (what a viewer reads):
        # the scene's, the sensors' snapshot and (_copy_commands) the controllers' commands as they came.
        copied = wire.scene_types(self.description)
        if self._measured_pub is not None:
            copied[wire.measured[1]] = self._measured_pub.msg_type
        self._throttle_pubs = {t: pub(m, topics.throttled(t), qos.STREAM) for t, m in copied.items()}
        self._commands_in: dict[str, bytes] = {}   # command topic -> the bytes of its newest message
        self._views = {p for t, p in (*self._state_pubs.items(), *self._applied_pubs.items()) if t not in followed}
        self._views.update(self._throttle_pubs.values())
        self._views.add(self._tf_pub)
        if self._markers_pub is not None:
            self._views.add(self._markers_pub)
        self._heard_views, self._views_checked = set(), float('-inf')   # see _heard
        self._held, self._previous = None, None   # what the next state carries: held applied, step before
        self._followers_only = Background('simulator-views')   # what no controller waits for
        self._views_to_draw: deque = deque()   # (call, args): views drawn while the loop waits

        self.manifests: dict[str, Manifest] = {}
        node.create_subscription(DiagnosticArray, topics.LOCKSTEP_READY, self._on_manifest, qos.LATCHED_READER)
        self.collector: StepCollector | None = None
        self._latest: dict[str, object] = {}   # realtime: last reply part per command topic
        self._published_at, self._expected_ns = 0.0, None   # realtime: when the step now out went, its stamp
        self._command_types = cv.command_types(self.description, wire.command_kinds)
        self._tap, self._tapped = self._recording_tap(recorders)
        for topic, msg_type in self._command_types.items():
            subscribe_parts(node, msg_type, topic, self._on_command, qos.STREAM, self._on_malformed,
                            with_bytes=True, taken=self._tap_command if self._tap is not None else None)
        for name, handler in ((topics.SRV_PAUSE, self._srv_pause), (topics.SRV_RESUME, self._srv_resume),
                              (topics.SRV_STEP, self._srv_step), (topics.SRV_RESET, self._srv_reset)):
            node.create_service(Trigger, name, handler)

    def _recording_tap(self, recorders: int):
        """With recorders: the tap that hands them every per-step topic (tether_msgs_py.tap),
        named with its types in the description, and publisher -> topic of the tapped ones."""
        if not recorders:
            return None, {}
        per_step = [*self._state_pubs.values(), *self._measured_view_pubs.values(), *self._applied_pubs.values(),
                    self._tf_pub, self._clock_pub, *filter(None, (self._measured_pub, self._markers_pub))]
        tapped = {p: p.topic_name for p in per_step}
        types = {topic: type_name_of(p.msg_type) for p, topic in tapped.items()}
        types.update({t: type_name_of(m) for t, m in self._command_types.items()})
        self.description = replace(self.description, tapped=types)
        return RecordingTap(self.node, self.counter), tapped

    # ---- protocol --------------------------------------------------------------------------

    def run(self) -> SimulatorStats:
        """Run to ``sim.done``; raises LockstepError naming the controller and topic at fault."""
        self.counter.publish(self._description_pub, self.description.to_msg())
        self.counter.publish(self._tf_static_pub, cdr.tf_message(seconds_to_ns(self.sim.snapshot().t),
                                                                 self._static_tf))
        self._publish_status(PAUSED if self.paused else RUNNING, self.sim.snapshot())
        try:
            self._await_manifests()
            self.collector = StepCollector({c: self._known_topics(self.manifests[c])
                                            for c in self.description.controllers})
            self._add_command_copies()
            self._await_subscribers()
            snap = self.sim.snapshot()
            wall0, t0 = time.monotonic(), snap.t
            while True:
                if self.pacing == REALTIME:   # how late this step goes out against the schedule
                    self._published_at, self._expected_ns = time.monotonic(), seconds_to_ns(snap.t)
                    self.stats.step_jitter_ms.append(1e3 * (self._published_at - wall0 - (snap.t - t0) / self.rate))
                self._publish_step(snap)
                self._flush_applied()
                if self.sim.done:
                    self._await_last_replies(snap)
                    break
                if self.pacing == LOCKSTEP:
                    replies = self._await_replies(snap)
                else:
                    replies = self._latest_replies(snap, wall0 + (snap.t + self.sim.control_dt - t0) / self.rate)
                self._hold_while_paused()
                if self._reset_requested:
                    snap = self._do_reset()
                    wall0, t0 = time.monotonic(), snap.t
                    continue
                self._announce_failures(snap)
                self._copy_commands()
                self.sim.apply(self._decode(replies))
                self._hold_applied(snap)
                snap = self.sim.advance()
                self.stats.steps += 1
                self._report_progress(snap, wall0)
        except LockstepError as err:
            self._drain_followers_only()
            if self._tap is not None:   # the recorders keep what the run did
                self._tap.publisher.wait_for_all_acked(FINAL_ACK_TIMEOUT)
            self._publish_status(FAILED, self.sim.snapshot(), str(err))
            self._status_pub.wait_for_all_acked(FINAL_ACK_TIMEOUT)   # followers learn why and stop
            raise
        self._hand_over()   # every step's views out before the last status and the counts
        self._publish_status(FINISHED, snap)
        print(f'{RUN_FINISHED} {snap.step}', flush=True)   # for the launcher: what ends now was done
        self.stats.t, self.stats.wall_s = snap.t, time.monotonic() - wall0
        # the last step reaches monitor and recorders (the tap acknowledged)
        self.counter.finish(self.description.recorders, frozenset(self.description.tapped))
        return self.stats

    def _report_progress(self, snap, wall0: float) -> None:
        """A PROGRESS line on stdout every PROGRESS_EVERY_S of wall time (the launcher shows it)."""
        now = time.monotonic()
        if now - self._last_progress >= PROGRESS_EVERY_S:
            self._last_progress = now
            total = getattr(self.sim, 'n_steps', None) or 0
            print(f'PROGRESS {snap.step} {total} {self.stats.steps / max(now - wall0, 1e-9):.0f}', flush=True)

    def _publish_step(self, snap) -> None:
        """The snapshot the controllers wait for, here; the beads, the copies and /clock (which no
        controller needs to answer) handed to the background thread, and the views, /tf and
        markers queued for the loop to draw while it waits, so they are encoded and go out while
        the controllers compute (measured: with a recorder listening, the views made a lockstep
        step 0.3 ms longer)."""
        views = self._views_now = self._views_this_step(snap.step)
        ns = self._step_ns = seconds_to_ns(snap.t)
        state = self.wire.state_wire(snap, self._previous, self._held, self.sim.control_dt, views=False)
        for topic, data in state.items():
            if topic in self._snapshot_topics:
                self._publish(self._state_pubs[topic], data, ns)
        shape = {t: d for t, d in state.items() if t not in self._snapshot_topics}   # e.g. the beads
        copies = {t: d for t, d in state.items() if t in self._throttle_pubs} if views else {}
        if self._measured_pub is not None:   # every step, in order: the sensors hold and delay fixes
            seen = self.sim.sensors.measure(snap)
            measured = self.wire.state_wire(seen, self._previous, self._held, self.sim.control_dt, views=False)
            self._publish(self._measured_pub, measured[self.wire.measured[0]], ns)
            self._followers_only.submit(self._publish_measured_views, seen, ns)
            if views:
                copies[self.wire.measured[1]] = measured[self.wire.measured[0]]
        self._previous = snap
        self.own_clock.set(ns)
        self._followers_only.submit(self._publish_followed, ns, views, shape, copies)
        if views:
            self._views_to_draw.append((self._publish_views, (snap, ns)))
            if self._wanted(self._tf_pub):
                self._views_to_draw.append((self._publish_tf, (snap, ns)))
            # Markers, costly to build: on views steps that are markers_every steps apart, or
            # with each wall-rate limited set of views.
            if self._wanted(self._markers_pub) and (self._view_period or snap.step % self.markers_every == 0):
                self._views_to_draw.append((self._publish_markers, (snap, ns)))

    def _publish_followed(self, ns: int, views: bool, shape: dict, copies: dict) -> None:
        """In the background thread: what only followers read of one step (``shape``, every
        step), the throttled copies of its topics on views steps, and /clock."""
        for topic, data in shape.items():
            self._publish(self._state_pubs[topic], data, ns)
        if views:
            self._publish_copies(copies)
        self._publish(self._clock_pub, cdr.clock(ns), ns)
        if self._tap is not None:
            self._tap.flush_if_due()

    # The views of a views step, drawn in pieces by the loop itself while it waits for replies
    # (_draw_while_waiting), 0.06-0.13 ms of Python each: drawn in the background thread they
    # held the GIL when a reply came, and the loop waited for all of them (measured: a views
    # step's reply taken 0.35 ms late).
    def _publish_views(self, snap, ns: int) -> None:
        for topic, data in self.wire.views(snap).items():
            self._publish(self._state_pubs[topic], data, ns, views=True)

    def _publish_tf(self, snap, ns: int) -> None:
        frames = transforms.dynamic_transforms(self.description.kind, snap)
        self._publish(self._tf_pub, cdr.tf_message(ns, frames), ns, views=True)

    def _publish_markers(self, snap, ns: int) -> None:
        self._publish(self._markers_pub, self.wire.markers(snap), ns, views=True)

    def _draw_while_waiting(self, answered) -> None:
        """Draw queued views one piece at a time until ``answered()``; then, if they have
        fallen more than MAX_VIEWS_BEHIND pieces behind, one more."""
        while self._views_to_draw and not answered():
            self._draw_next()
            self.waiter.spin_once(0.0)
        if len(self._views_to_draw) > MAX_VIEWS_BEHIND:
            self._draw_next()

    def _draw_next(self) -> None:
        call, args = self._views_to_draw.popleft()
        call(*args)

    def _hand_over(self) -> None:
        """Everything of the steps already taken out to the followers: the views still to
        draw, the background thread's work, the tap's batch."""
        while self._views_to_draw:
            self._draw_next()
        self._followers_only.drain()
        if self._tap is not None:
            self._tap.flush()

    def _publish_copies(self, copies: dict) -> None:
        for topic, data in copies.items():
            self._publish(self._throttle_pubs[topic], data, views=True)

    def _add_command_copies(self) -> None:
        """Throttled copies of the command topics the controllers announced (only those: each
        is a topic on the graph)."""
        for topic in self.collector.owner:
            if topic not in self._throttle_pubs:
                self._throttle_pubs[topic] = self.node.create_publisher(
                    self._command_types[topic], topics.throttled(topic), qos.STREAM)
                self._views.add(self._throttle_pubs[topic])

    def _copy_commands(self) -> None:
        """On a views step, the throttled copies of the commands that answered it, as they came:
        a viewer then reads no topic of the controllers' every step (each reader costs the
        controller a delivery per step, on the lockstep path)."""
        if self._views_now and self._commands_in:
            self._followers_only.submit(self._publish_copies, self._commands_in)
            self._commands_in = {}

    def _publish_measured_views(self, seen, ns: int) -> None:
        for topic, data in self.wire.measured_views(seen).items():
            self._publish(self._measured_view_pubs[topic], data, ns)

    def _drain_followers_only(self) -> None:
        """Before the run's last status: the steps already taken reach the followers."""
        try:
            self._hand_over()
        except LockstepError:
            pass   # the run fails already; its own error is the one to report

    def _heard(self) -> bool:
        """Whether anyone subscribes to a view for tools: else they are not even encoded.
        Looked up at most every VIEW_CHECK_S of wall time (a call per view), so a tool that
        subscribes mid-run gets the views from a step or so later."""
        now = time.monotonic()
        if now >= self._views_checked + VIEW_CHECK_S:
            self._views_checked = now
            self._heard_views = {p for p in self._views if p.get_subscription_count()}
        return bool(self._heard_views)

    def _views_this_step(self, step: int) -> bool:
        """Whether this step's views go out: someone subscribes, and it is a views_every step
        (with a recorder) or the last ones went out view_period ago. A screen needs no more
        than that, and each view is a DDS write per step (a lockstep run publishes 1,000+
        steps/s; with every step's views a recorder cost 35% of the rate, measured)."""
        if not self._heard() and self._tap is None:
            return False
        if self.views_every:
            return step % self.views_every == 0
        now = time.monotonic()
        if now < self._views_due:
            return False
        self._views_due = now + self._view_period
        return True

    def _publish(self, publisher, data: bytes, ns: int = 0, views: bool = False) -> None:
        """Views for tools go out on DDS only in a step whose views go out (``views``, from
        ``_views_this_step``) and while someone subscribes (each costs a DDS write, and the
        same step is in /formation/state); everything else always. A tapped topic's message
        also goes to the recorders' tap, stamped ``ns``: every one, the views of views steps
        included, whoever else subscribes."""
        on_wire = publisher not in self._views or (views and publisher in self._heard_views)
        if on_wire:
            self.counter.publish(publisher, data)
        topic = self._tapped.get(publisher)
        if topic is not None and (on_wire or views):
            if not on_wire:
                self.counter.count(publisher)
            self._tap.add(topic, ns, data)

    def _wanted(self, view) -> bool:
        """Whether a view that is costly to build (/tf, markers) has a reader this step."""
        return view is not None and (view in self._heard_views or view in self._tapped)

    def _tap_command(self, topic: str, data: bytes) -> None:
        """Every message taken on a command topic, as it came, to the recorders' tap, stamped
        with the step it answers (or, early or stale, the step out when it came)."""
        self._tap.add(topic, self._step_ns, data)

    def _await_last_replies(self, snap) -> None:
        """With recorders, the controllers' replies to the last step (which nothing waits
        for) are taken before the run ends, so that the tap hands them over too."""
        if self._tap is None or self.collector is None:
            return
        ns = seconds_to_ns(snap.t)
        if self.pacing == LOCKSTEP:
            self.collector.expect(ns)

        def answered() -> bool:
            if self.pacing == LOCKSTEP:
                return self.collector.complete
            return all(getattr(self._latest.get(t), 'ns', None) == ns for t in self.collector.owner)
        if not self.waiter.spin_until(answered, self.step_timeout, poll_s=0.01):
            self._warn_once('last_replies', f'no reply to the last step (t={snap.t} s) within {self.step_timeout} s: '
                                            f'the recording holds none')

    def _hold_applied(self, snap) -> None:
        """What is applied from ``snap`` on, stamped with it; published after the next step's
        snapshot (``_flush_applied``), off the controllers' path, since only followers read it
        (where it also rides on the next state, its own topics are views: encoded when heard)."""
        self._held = self.sim.applied.copy()
        views = self._views_now
        self._applied = (self._held, snap.t, views) if not self.wire.applied_in_state or views else None

    def _flush_applied(self) -> None:
        if self._applied is not None:
            self._followers_only.submit(self._publish_applied, *self._applied, self._step_ns)
        self._applied = None

    def _publish_applied(self, applied, t: float, views: bool, ns: int) -> None:
        """In the background thread: the thrust (or torque) held over the interval from t,
        which goes out with the step after it (sim time ns)."""
        for topic, data in self.wire.applied_wire(self.description, applied, t).items():
            self._publish(self._applied_pubs[topic], data, ns, views)

    def _announce_failures(self, snap) -> None:
        """A thruster failure that acts from this interval on (core.plant.thrusters): logged, in
        the summary, and a status naming the thruster and the time for followers and the recording."""
        thrusters = getattr(self.sim, 'thrusters', None)
        struck = {(f['body'], f['mode'], f['at_s']) for f in self.stats.failures}
        for f in () if thrusters is None else thrusters.spec.failures:
            body = self.description.body_names[f.body]
            if snap.t >= f.at_s and (body, f.mode, f.at_s) not in struck:
                self.stats.failures.append({'body': body, 'mode': f.mode, 'at_s': f.at_s, 't': snap.t})
                text = f'thruster of {body} {f.mode} from t = {snap.t:g} s (failure at {f.at_s:g} s)'
                self.node.get_logger().warning(text)
                self._publish_status(RUNNING, snap, text)

    def _warn_once(self, kind: str, text: str) -> None:
        if kind not in self._warned:
            self._warned.add(kind)
            self.node.get_logger().warning(f'{text} [{kind}; counting further ones]')

    def _known_topics(self, manifest: Manifest) -> Manifest:
        """The manifest without topics this simulator has no actuator for (e.g. a satellite the
        scenario lacks): waiting for them would stall lockstep on messages nobody takes."""
        unknown = [t for t in manifest.command_topics if t not in self._command_types]
        if unknown:
            self.stats.unknown_topics += len(unknown)
            self._warn_once('unknown_topics', f'ignoring command topics {unknown} of {manifest.controller!r}: '
                                              f'no such actuator in this scenario')
        return Manifest(manifest.controller, tuple(t for t in manifest.command_topics if t in self._command_types))

    def _await_manifests(self) -> None:
        wanted = self.description.controllers
        if not self.waiter.spin_until(lambda: all(c in self.manifests for c in wanted), self.startup_timeout):
            missing = [c for c in wanted if c not in self.manifests]
            raise LockstepError(f'lockstep: controller(s) {missing} never announced themselves on '
                                f'{topics.LOCKSTEP_READY} within {self.startup_timeout} s')

    def _await_subscribers(self) -> None:
        """``followers`` (monitor, recorders) must hear step 0: transient-local history lives
        only as long as this process, and a short run can end before a late subscriber has
        joined. The ``recorders`` among them take the per-step topics from the tap, so they
        must have subscribed to it; everyone else reads the snapshot topics (the controllers
        too) and what is followed. The views for tools need no reader. The description and
        status, already published, must also have been acknowledged by everyone: a simulator
        killed at step 1 must not leave a recording without them; and the tap's handshake by
        the recorders."""
        controllers = len(self.description.controllers)
        n = self.followers - self.recorders   # the followers that read the per-step topics over DDS
        everyone = self.followers + controllers
        snapshot = set(self.wire.snapshot_types(self.description))
        want = {p: n + controllers if t in snapshot else n
                for t, p in (*self._state_pubs.items(), *self._applied_pubs.items()) if p not in self._views}
        latched = (self._description_pub, self._status_pub)
        want.update({p: everyone for p in latched})
        want[self._tf_static_pub] = self.recorders
        if self._tap is not None:
            want[self._tap.publisher] = self.recorders
        # With sensors each controller reads the true or the measured snapshot.
        either, readers = (), n + controllers
        if self._measured_pub is not None:
            either = (self._state_pubs[self.wire.measured[0]], self._measured_pub)
            want[either[0]] = n

        def short() -> list[str]:
            both = sum(p.get_subscription_count() for p in either)
            return sorted([f'{p.topic_name} ({p.get_subscription_count()}/{k})' for p, k in want.items()
                           if p.get_subscription_count() < k]
                          + ([f'{" + ".join(p.topic_name for p in either)} ({both}/{readers})']
                             if either and both < readers else []))
        if self.followers and not self.waiter.spin_until(lambda: not short(), self.startup_timeout):
            raise LockstepError(f'lockstep: followers missing on {short()} within {self.startup_timeout} s')
        timeout = Duration(seconds=self.startup_timeout)
        if self._tap is not None:
            self._tap.handshake()
            latched += (self._tap.publisher,)
        unacked = [p.topic_name for p in latched if not p.wait_for_all_acked(timeout)]
        if unacked:
            raise LockstepError(f'lockstep: {unacked} not acknowledged by every subscriber '
                                f'within {self.startup_timeout} s')

    def _await_replies(self, snap) -> dict:
        self.collector.expect(seconds_to_ns(snap.t))
        self._draw_while_waiting(lambda: self.collector.complete)
        if not self.waiter.spin_until(lambda: self.collector.complete, self.step_timeout, poll_s=0.01):
            raise LockstepError(self._timeout_message(snap))
        return self.collector.replies()

    def _timeout_message(self, snap) -> str:
        alive = set(self.node.get_node_names())
        lines = [f"lockstep: no command from controller '{c}' on {t} for step {snap.step} "
                 f"(t={snap.t} s) within {self.step_timeout} s"
                 + ('' if c in alive else f"; node '{c}' has left the ROS graph")
                 for c, t in self.collector.missing()]
        return '\n'.join(lines)

    def _latest_replies(self, snap, deadline: float) -> dict:
        """Realtime: spin until the wall deadline, then take each controller's newest reply."""
        if deadline < time.monotonic():
            self.stats.overruns += 1   # the previous step took longer than its wall interval
        self.waiter.spin_once(0.0)
        self._draw_while_waiting(lambda: time.monotonic() >= deadline)
        while (left := deadline - time.monotonic()) > 0:
            self.waiter.spin_once(left)
        now = seconds_to_ns(snap.t)
        replies = {c: {} for c in self.description.controllers}
        for topic, owner in self.collector.owner.items():
            part = self._latest.get(topic)
            if part is None or part.ns != now:
                self.stats.held[owner] = self.stats.held.get(owner, 0) + 1
            if part is not None:
                replies[owner][topic] = part
        return replies

    def _decode(self, replies: dict) -> dict:
        commands = {}
        for controller, parts in replies.items():
            try:
                commands[controller] = cv.command_from_parts(self.description, parts)
            except ValueError as err:
                self.stats.rejected += 1
                self._warn_once('rejected', f'rejected command from {controller!r}: {err}; it gets no command '
                                            f'this interval')
                commands[controller] = Command()
        return commands

    # ---- callbacks -------------------------------------------------------------------------

    def _on_manifest(self, msg) -> None:
        for manifest in Manifest.from_msg(msg):
            if manifest.controller in self.description.controllers:
                self.manifests[manifest.controller] = manifest
            else:
                self.node.get_logger().warning(f'ignoring manifest of {manifest.controller!r}: '
                                               f'not a controller of this scenario')

    def _on_command(self, topic: str, part, data: bytes) -> None:
        if self.collector is None:
            return   # before the manifests: transient-local redelivers what matters
        if topic in self._throttle_pubs:   # an announced topic
            self._commands_in[topic] = data
        if self.pacing == LOCKSTEP:
            self.collector.add(topic, part)
            if self.collector.stale > self.stats.stale:
                self._warn_once('stale', f'dropped a reply on {topic} stamped {part.ns} ns: a step already left')
            if self.collector.early > self.stats.early:
                self._warn_once('early', f'dropped a reply on {topic} stamped {part.ns} ns: ahead of the current step')
            self.stats.stale, self.stats.early = self.collector.stale, self.collector.early
        else:
            if part.ns == self._expected_ns:   # a reply for the step now out: how long it took
                self.stats.reply_latency_ms.append(1e3 * (time.monotonic() - self._published_at))
            self._latest[topic] = part

    def _on_malformed(self, topic: str, err) -> None:
        self.stats.malformed += 1
        self._warn_once('malformed', f'dropped a message on {topic}: {err}')

    def _hold_while_paused(self) -> None:
        if self.paused and not self._single_steps:   # a recording holds every step up to the pause
            self._hand_over()
        while self.paused and not self._single_steps and not self._reset_requested:
            self.waiter.spin_once(0.1)
        self._single_steps = max(0, self._single_steps - 1)

    def _do_reset(self):
        self._reset_requested = False
        self.sim.reset()
        self._latest.clear()
        self._commands_in.clear()
        self._hand_over()
        self._applied, self._held, self._previous = None, None, None
        self.stats = SimulatorStats(unknown_topics=self.stats.unknown_topics)   # the topics stay ignored
        return self.sim.snapshot()

    def _publish_status(self, state: str, snap, detail: str = '') -> None:
        self.counter.publish(self._status_pub, status_message(state, snap.t, snap.step, detail))

    # ---- services (std_srvs/Trigger) -------------------------------------------------------

    def _srv_pause(self, _req, res):
        self.paused, res.success, res.message = True, True, 'paused'
        self._publish_status(PAUSED, self.sim.snapshot())
        return res

    def _srv_resume(self, _req, res):
        self.paused, res.success, res.message = False, True, 'running'
        self._publish_status(RUNNING, self.sim.snapshot())
        return res

    def _srv_step(self, _req, res):
        res.success = self.paused
        res.message = 'stepping one control interval' if self.paused else 'not paused: call pause first'
        self._single_steps += int(self.paused)
        return res

    def _srv_reset(self, _req, res):
        res.success = hasattr(self.sim, 'reset')
        res.message = 'resetting to step 0' if res.success else 'this simulation cannot reset'
        self._reset_requested = res.success
        return res
