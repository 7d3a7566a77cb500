"""A sampled-data half-spring: the thrust of section 6.1 decided once per control interval.

The half-spring law (eq 6.3) fires F_t while rho_ij < rho_o - Q_d. Sampled every dt and held,
it cannot switch off when the tether is back in the dead band, so each firing lasts a whole
interval, overshoots the 0.1 m band and the tether rebounds into the next firing: ten times the
delta-V of the law evaluated continuously (docs/findings.md). This law knows it is sampled.
From rho and rho_dot at the start of the interval (eqs 5.51-5.52) it predicts the free drift
rho + rho_dot dt; only if that ends below the dead band's floor rho_o - Q_d does the pair fire,
and then with the mean force that changes rho_dot by exactly what is needed in one interval:

    v* = max(0, rho_o - Q_d - rho) / T_r        the separation rate that brings the tether back
                                                 into the band in about T_r (0 inside the band)
    F  = min(mu (v* - rho_dot) / dt, F_t),      mu = m_i m_j / (m_i + m_j)

(a pair's equal and opposite forces along the tether change rho_dot by F dt / mu). The
approach is stopped rather than reflected: the continuous law's bounce costs 2 |rho_dot| per
firing and keeps the breathing's energy; stopping costs |rho_dot| and takes it out. The force is
a mean over the interval, which pulse-modulated thrusters of F_max = F_t realise exactly in
impulse (``tether_sim.core.plant.thrusters``, ``actuators.thrusters`` of a scenario).
"""
import numpy as np

from tether_msgs_py.conversions import THRUST
from tether_msgs_py.description import FORMATION
from tether_sim.core import kernel
from tether_sim.core.batch_snapshot import BatchCommand, BatchSnapshot, pair_forces_on_bodies
from tether_sim.core.snapshot import Command, FormationSnapshot
from tether_sim.fields import Field

from .registry import LawSpec, Variant


class ThrusterHalfSpringPwm:
    def __init__(self, control_dt: float, thrust_n: float = 2.0, deadband_m: float = 0.1,
                 recovery_s: float = 10.0):
        self.dt, self.thrust_n, self.deadband_m, self.recovery_s = control_dt, thrust_n, deadband_m, recovery_s
        self._pairs, self._pairs64 = None, None

    def pair_force(self, snap: FormationSnapshot) -> np.ndarray:
        """(T,) mean force of each tether's pair over the coming interval, >= 0 (pushing apart)."""
        floor = snap.unstretched_length - self.deadband_m
        rho, rate = snap.tether_length, snap.tether_rate
        target = np.maximum(floor - rho, 0.0) / self.recovery_s
        fire = (rho + rate * self.dt < floor) & (rate < target)
        m = snap.masses[snap.tether_pairs]
        mu = m[:, 0] * m[:, 1] / (m[:, 0] + m[:, 1])
        return np.where(fire, np.minimum(mu * (target - rate) / self.dt, self.thrust_n), 0.0)

    def command(self, snap: FormationSnapshot) -> Command:
        """The pairs' forces on their bodies. The compiled kernel does it in one call (4 us
        against 60 here; the same operations in the same order, so the same bits: the firing
        pattern is chaotic, docs/findings.md); ``reference`` is the numpy code, run where the
        kernel is not built or not asked for (TETHER_KERNEL=numpy)."""
        k = kernel.module()
        arrays = (snap.position, snap.masses, snap.tether_length, snap.tether_rate, snap.unstretched_length)
        if k is None or not all(a.flags.c_contiguous and a.dtype == np.float64 for a in arrays):
            return self.reference(snap)
        if snap.tether_pairs is not self._pairs:   # one formation per run: converted once
            self._pairs, self._pairs64 = snap.tether_pairs, np.ascontiguousarray(snap.tether_pairs, np.int64)
        out = np.empty(snap.position.shape)
        k.half_spring_pwm(snap.position, self._pairs64, snap.masses, snap.tether_length, snap.tether_rate,
                          snap.unstretched_length, float(self.dt), float(self.thrust_n), float(self.deadband_m),
                          float(self.recovery_s), out)
        return Command(thrust=out)

    def reference(self, snap: FormationSnapshot) -> Command:
        force = self.pair_force(snap)
        thrust = np.zeros_like(snap.position)
        fire = force > 0.0
        if fire.any():
            i, j = snap.tether_pairs[fire, 0], snap.tether_pairs[fire, 1]
            u = snap.position[j] - snap.position[i]
            u *= (force[fire] / np.linalg.norm(u, axis=1))[:, None]
            np.add.at(thrust, i, -u)
            np.add.at(thrust, j, u)
        return Command(thrust=thrust)


class BatchThrusterHalfSpringPwm:
    """The sampled-data half-spring of every scenario of a batch (section 6.1, eqs 5.51-5.52,
    6.3), each with its own F_t, Q_d and T_r: ``ThrusterHalfSpringPwm.command`` of each row in
    one vectorised call (the pulse modulation is the plant's: ``core.batch_control.BatchThrusters``)."""

    def __init__(self, laws):
        self.thrust_n, self.deadband_m, self.recovery_s = (   # (B, 1) each
            np.array([[getattr(law, name)] for law in laws]) for name in ('thrust_n', 'deadband_m', 'recovery_s'))
        self.dt = laws[0].dt   # one control interval: one batch key

    def command(self, snap: BatchSnapshot) -> BatchCommand:
        floor = snap.unstretched_length - self.deadband_m
        rho, rate = snap.tether_length, snap.tether_rate
        target = np.maximum(floor - rho, 0.0) / self.recovery_s
        fire = (rho + rate * self.dt < floor) & (rate < target)
        if not fire.any():
            return BatchCommand(thrust=np.zeros_like(snap.position))
        pairs = snap.tether_pairs
        m = snap.masses[:, pairs]   # (B, T, 2)
        mu = m[..., 0] * m[..., 1] / (m[..., 0] + m[..., 1])
        force = np.where(fire, np.minimum(mu * (target - rate) / self.dt, self.thrust_n), 0.0)
        u = snap.position[:, pairs[:, 1]] - snap.position[:, pairs[:, 0]]
        u = u * (force / np.linalg.norm(u, axis=-1))[..., None]
        return BatchCommand(thrust=pair_forces_on_bodies(pairs, snap.position.shape[1], u))


SPEC = LawSpec(
    name='thruster_half_spring_pwm',
    summary='a sampled-data half-spring: from rho and rho_dot at each interval\'s start, the mean pair force '
            'that stops the tether at the dead band\'s floor (section 6.1, for pulse-modulated thrusters)',
    fields={
        'thrust_n': Field('number', 2.0, 'F_t, the largest mean force of each of the pair (eq 6.3)', 'N',
                          minimum=0.0, exclusive_minimum=True),
        'deadband_m': Field('number', 0.1, 'Q_d, the dead band below rho_o (eq 6.3)', 'm', minimum=0.0),
        'recovery_s': Field('number', 10.0, 'T_r: a tether below the dead band is brought back at '
                            '(rho_o - Q_d - rho) / T_r', 's', minimum=0.0, exclusive_minimum=True),
    },
    models={FORMATION: Variant((THRUST,), lambda ctx, p: ThrusterHalfSpringPwm(
        ctx.control_dt, p['thrust_n'], p['deadband_m'], p['recovery_s']), batch=BatchThrusterHalfSpringPwm)},
)
