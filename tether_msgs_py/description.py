"""The run's static description, published once (latched) on ``topics.DESCRIPTION``.

Per-step messages carry only what changes; what a receiver also needs to rebuild a snapshot
(names, tether pairs, masses, control interval, beads per tether) and what a recorder stores as metadata (the
fully resolved scenario) travels here, as JSON in a std_msgs/String (floats survive JSON
exactly: Python writes the shortest repr that round-trips).
"""
from __future__ import annotations

import functools
import json
from dataclasses import dataclass, field

import numpy as np
from std_msgs.msg import String

FORMATION = 'formation'
RIGID_BODY = 'rigid_body'


@dataclass(frozen=True)
class Description:
    kind: str                             # FORMATION or RIGID_BODY
    control_dt: float                     # s, one lockstep step
    controllers: tuple[str, ...] = ()     # node names the simulator waits for in lockstep
    body_names: tuple[str, ...] = ()      # formation only
    tether_names: tuple[str, ...] = ()
    tether_pairs: tuple[tuple[int, int], ...] = ()
    masses: tuple[float, ...] = ()        # kg
    n_rotors: int = 0                     # rigid body only: 0 or 3
    beads: int = 0                        # formation only: beads per lumped-mass tether (0: massless)
    recorders: int = 0                    # recorders that take this simulator's tap (tether_msgs_py.tap)
    tapped: dict = field(default_factory=dict)   # topic -> type of each per-step topic handed to them on it
    scenario: dict = field(default_factory=dict)  # fully resolved scenario, for the record

    def __post_init__(self):
        if self.kind not in (FORMATION, RIGID_BODY):
            raise ValueError(f'description kind must be {FORMATION!r} or {RIGID_BODY!r}, not {self.kind!r}')

    @functools.cached_property
    def pair_array(self) -> np.ndarray:
        """``tether_pairs`` as a read-only (T, 2) int array, built once for every snapshot."""
        return _read_only(np.array(self.tether_pairs, dtype=int).reshape(len(self.tether_names), 2))

    @functools.cached_property
    def mass_array(self) -> np.ndarray:
        """``masses`` as a read-only (N,) array, built once for every snapshot."""
        return _read_only(np.array(self.masses, dtype=float))

    @classmethod
    def of_formation(cls, snapshot, control_dt: float, controllers=(), scenario=None) -> Description:
        return cls(kind=FORMATION, control_dt=control_dt, controllers=tuple(controllers),
                   body_names=tuple(snapshot.body_names), tether_names=tuple(snapshot.tether_names),
                   tether_pairs=tuple((int(i), int(j)) for i, j in np.asarray(snapshot.tether_pairs)),
                   masses=tuple(float(m) for m in snapshot.masses), scenario=scenario or {},
                   beads=0 if snapshot.bead_position is None else int(snapshot.bead_position.shape[1]))

    @classmethod
    def of_rigid_body(cls, snapshot, control_dt: float, controllers=(), scenario=None) -> Description:
        return cls(kind=RIGID_BODY, control_dt=control_dt, controllers=tuple(controllers),
                   n_rotors=len(snapshot.rotor_rates), scenario=scenario or {})

    def to_msg(self) -> String:
        """The JSON; ``beads`` and ``tapped`` only when there are some, so a massless run's
        description without recorders is the one it always was, byte for byte (a reader takes a
        missing key as empty)."""
        doc = {k: getattr(self, k) for k in self.__dataclass_fields__
               if k not in ('beads', 'tapped') or getattr(self, k)}
        return String(data=json.dumps(doc))

    @classmethod
    def from_msg(cls, msg: String) -> Description:
        doc = json.loads(msg.data)
        for key in ('controllers', 'body_names', 'tether_names', 'masses'):
            doc[key] = tuple(doc.get(key, ()))
        doc['tether_pairs'] = tuple(tuple(p) for p in doc.get('tether_pairs', ()))
        return cls(**doc)


def _read_only(a: np.ndarray) -> np.ndarray:
    a.flags.writeable = False
    return a
