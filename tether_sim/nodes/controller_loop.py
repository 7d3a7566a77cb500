"""Controller side of the run: reply to each step's snapshot with the law's command.

``law`` is any object with ``command(snapshot) -> Command`` (tether_control.laws); ``outputs``
names the command kinds it produces (``conversions.THRUST``/``REELS``/``TORQUE``); ``measured``
makes it read the sensors' snapshot (``/formation/measured_state``) instead of the true one. Once the
simulator's description is known, the loop creates its command publishers and latches its
manifest; each complete snapshot is answered with one message per command topic stamped with
the snapshot's stamp (never the node clock, so a reply only ever counts for the step it was
computed from).
"""
from __future__ import annotations

from diagnostic_msgs.msg import DiagnosticArray
from rclpy.clock import Clock, ClockType

from tether_msgs_py import conversions as cv, topics
from tether_msgs_py.description import Description
from tether_msgs_py.lockstep import Manifest
from tether_sim.nodes import qos
from tether_sim.nodes.listener import SnapshotListener
from tether_sim.nodes.published_counts import PublishedCounter

MATCH_POLL_S = 0.01   # wall s between checks that the command publishers have matched


class ControllerLoop:
    def __init__(self, node, law, outputs, measured: bool = False):
        self.node, self.law, self.outputs = node, law, tuple(outputs)
        self.listener = SnapshotListener(node, self._reply, self._announce, measured=measured)
        self.replies = 0
        self.last_step = -1   # the step of the last snapshot answered
        self._pubs, self._ready = {}, None
        self.counter = PublishedCounter(node)

    def run(self) -> int:
        code = self.listener.run()
        description = self.listener.description
        if description is not None:
            self.counter.finish(description.recorders, frozenset(description.tapped))
        else:
            self.counter.finish(0)
        return code

    def _announce(self, desc: Description) -> None:
        """Command publishers now; the manifest once each has matched the simulator (recorders
        get the commands from the simulator's tap, tether_msgs_py.tap)."""
        self._pubs = {t: self.node.create_publisher(m, t, qos.STREAM)
                      for t, m in cv.command_types(desc, self.outputs).items()}
        self._ready = self.node.create_publisher(DiagnosticArray, topics.LOCKSTEP_READY, qos.LATCHED)

        def announce_when_matched() -> None:
            if all(p.get_subscription_count() >= 1 for p in self._pubs.values()):
                self.node.destroy_timer(timer)
                self.counter.publish(self._ready, Manifest(self.node.get_name(), tuple(self._pubs)).to_msg())
        # A wall-clock timer: sim time stands still until the run starts.
        timer = self.node.create_timer(MATCH_POLL_S, announce_when_matched, clock=Clock(clock_type=ClockType.STEADY_TIME))

    def _reply(self, snap) -> None:
        command = self.law.command(snap)
        for topic, data in cv.command_wire(command, snap.t, self.listener.description, self.outputs).items():
            self.counter.publish(self._pubs[topic], data)
        self.replies += 1
        self.last_step = snap.step
