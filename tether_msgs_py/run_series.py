"""A whole run rebuilt from its messages: for the monitor (live) and for recordings (offline).

State parts assemble into snapshots (SnapshotAssembler); what was applied over [t_k, t_k+1)
is joined to step k, whichever arrives first: a formation's thrust comes with step k+1's
``/formation/state`` (its body joints' effort), a rigid body's torque on ``torque_applied``
stamped t_k. The result is the core's own series type, grown as steps arrive, so metrics computed
from it are those of the in-process run to the bit.
"""
from __future__ import annotations

import numpy as np

from tether_msgs_py import topics
from tether_msgs_py.assembler import SnapshotAssembler
from tether_msgs_py.conversions import held_thrust
from tether_msgs_py.description import FORMATION, Description
from tether_sim.core.series import FormationSeries
from tether_sim.core.timebase import seconds_to_ns


def applied_topics(description: Description) -> tuple[str, ...]:
    """Topics a follower reads for what was applied (a formation's ride on its state)."""
    return () if description.kind == FORMATION else (topics.RIGID_TORQUE_APPLIED,)


class RunSeries:
    def __init__(self, description: Description):
        self.description = description
        self.formation = description.kind == FORMATION
        self.assembler = SnapshotAssembler(description)
        self._applied_topics = frozenset(applied_topics(description))
        self._applied: dict[int, np.ndarray] = {}   # stamp ns -> (N, 3) thrust or (1, 3) torque
        self._row: dict[int, int] = {}              # stamp ns -> row of the series
        self.series: FormationSeries | None = None  # formation runs
        self._rigid: list = []                      # rigid-body runs: snapshots
        self.last = None                            # newest snapshot
        self.steps_received = 0

    def add(self, topic: str, part):
        """Any part of the run (offline use); returns the snapshot it completed, else None."""
        if topic in self._applied_topics:
            self.add_applied(topic, part)
            return None
        if self.formation and topic == topics.STATE and (held := held_thrust(self.description, part)):
            self._join(*held)
        snap = self.assembler.add(topic, part)
        if snap is not None:
            self.add_snapshot(snap)
        return snap

    def add_applied(self, topic: str, part) -> None:
        """A rigid body's applied torque, stamped with the step it was applied from."""
        self._applied[part.ns] = np.array([part.torque])

    def _join(self, ns: int, thrust: np.ndarray) -> None:
        self._applied[ns] = thrust
        if ns in self._row:
            self.series.set_thrust(self._row[ns], thrust)

    def add_snapshot(self, snap) -> None:
        ns = seconds_to_ns(snap.t)
        if self.formation:
            if self.series is None:
                self.series = FormationSeries.for_snapshot(snap)
            self._row[ns] = self.series.size
            self.series.append(snap, self._applied.get(ns))
        else:
            self._rigid.append(snap)
        self.last = snap
        self.steps_received += 1

    @property
    def thrust_missing(self) -> int:
        """Rows before the last with no applied thrust or torque message (taken as zero)."""
        stamps = [seconds_to_ns(s.t) for s in self._rigid] if not self.formation else list(self._row)
        return sum(ns not in self._applied for ns in stamps[:-1])

    def rigid_states(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """t (S,), model states (S, 6 or 9) as the core integrates them, applied torque (S, 3)."""
        t = np.array([s.t for s in self._rigid])
        states = np.array([np.concatenate([s.euler_313, s.omega_body, s.rotor_rates]) for s in self._rigid])
        zero = np.zeros((1, 3))
        torque = np.array([self._applied.get(seconds_to_ns(s.t), zero)[0] for s in self._rigid])
        return t, states, torque
