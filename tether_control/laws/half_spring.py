"""Thrusters as half-springs (section 6.1, eq 6.3).

Tethers pull but cannot push; a pair of thrusters supplies the missing compression. For each
tether shorter than rho_o - Q_d both of its bodies fire with force F_t along the tether, away
from each other; between rho_o - Q_d and rho_o the pair drifts freely (the dead band).
"""
import numpy as np

from tether_msgs_py.conversions import THRUST
from tether_msgs_py.description import FORMATION
from tether_sim.core import kernel
from tether_sim.core.batch_snapshot import BatchCommand, BatchSnapshot, pair_forces_on_bodies
from tether_sim.core.snapshot import Command, FormationSnapshot
from tether_sim.fields import Field

from .registry import LawSpec, Variant


class ThrusterHalfSpring:
    def __init__(self, thrust_n: float = 2.0, deadband_m: float = 0.1):
        self.thrust_n = thrust_n
        self.deadband_m = deadband_m
        self._pairs, self._pairs64 = None, None

    @property
    def kernel_half_spring(self) -> tuple[float, float]:
        """(F_t, Q_d): what the kernel needs to ask this law at every RK4 stage itself
        (FormationSimulation._kernel_half_spring; the seed fidelity's stage evaluation)."""
        return self.thrust_n, self.deadband_m

    def firing(self, length: np.ndarray, unstretched: np.ndarray) -> np.ndarray:
        """Which tethers' thruster pairs fire: rho_ij < rho_o - Q_d (eq 6.3)."""
        return length < unstretched - self.deadband_m

    def command(self, snap: FormationSnapshot) -> Command:
        """Each firing pair pushes its bodies apart along r_ij; a body's thrust is the sum over
        its tethers, added tether by tether. The compiled kernel does it in one call (2 us a
        step against 20 here; the same operations, so the same bits); ``reference`` is the numpy
        code, run where the kernel is not built or not asked for (TETHER_KERNEL=numpy)."""
        k = kernel.module()
        if k is None or not (snap.position.flags.c_contiguous and snap.tether_length.flags.c_contiguous
                             and snap.unstretched_length.flags.c_contiguous):
            return self.reference(snap)
        if snap.tether_pairs is not self._pairs:   # one formation per run: converted once
            self._pairs, self._pairs64 = snap.tether_pairs, np.ascontiguousarray(snap.tether_pairs, np.int64)
        out = np.empty(snap.position.shape)
        k.half_spring(snap.position, self._pairs64, snap.tether_length, snap.unstretched_length,
                      float(self.deadband_m), float(self.thrust_n), out)
        return Command(thrust=out)

    def reference(self, snap: FormationSnapshot) -> Command:
        fire = self.firing(snap.tether_length, snap.unstretched_length)
        if not fire.any():
            return Command(thrust=np.zeros_like(snap.position))
        pairs = snap.tether_pairs
        r = snap.position[pairs[:, 1]] - snap.position[pairs[:, 0]]
        f = np.where(fire[:, None], self.thrust_n * (r / np.sqrt((r * r).sum(axis=1))[:, None]), 0.0)
        return Command(thrust=pair_forces_on_bodies(pairs, len(snap.position), f[None])[0])


class BatchThrusterHalfSpring:
    """The half-spring of every scenario of a batch (eq 6.3), each with its own F_t and Q_d:
    ``ThrusterHalfSpring.command`` of each row, in one vectorised call."""

    def __init__(self, laws):
        self.thrust_n = np.array([[[law.thrust_n]] for law in laws], float)   # (B, 1, 1)
        self.deadband_m = np.array([[law.deadband_m] for law in laws], float)  # (B, 1)

    def command(self, snap: BatchSnapshot) -> BatchCommand:
        fire = snap.tether_length < snap.unstretched_length - self.deadband_m   # (B, T)
        if not fire.any():
            return BatchCommand(thrust=np.zeros_like(snap.position))
        pairs = snap.tether_pairs
        r = snap.position[:, pairs[:, 1]] - snap.position[:, pairs[:, 0]]
        f = np.where(fire[..., None], self.thrust_n * (r / np.sqrt((r * r).sum(axis=-1))[..., None]), 0.0)
        return BatchCommand(thrust=pair_forces_on_bodies(pairs, snap.position.shape[1], f))


SPEC = LawSpec(
    name='thruster_half_spring',
    summary='thrusters as half-springs: a pair fires apart while its tether is shorter than rho_o - Q_d (section 6.1)',
    fields={
        'thrust_n': Field('number', 2.0, 'F_t, thrust of each of the pair (eq 6.3)', 'N', minimum=0.0,
                          exclusive_minimum=True),
        'deadband_m': Field('number', 0.1, 'Q_d, dead band below rho_o before firing (eq 6.3)', 'm',
                            minimum=0.0),
    },
    models={FORMATION: Variant((THRUST,), lambda ctx, p: ThrusterHalfSpring(p['thrust_n'], p['deadband_m']),
                               batch=BatchThrusterHalfSpring)},
)
