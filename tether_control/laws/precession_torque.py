"""Control method 3 (section 6.3): thrust so the body precesses about the orbit normal at orbit rate.

The thrusters supply M_thrusters = M_req - M_gg: the torque precession needs (eq 6.14) less what
gravity gradient already gives (eq 4.31). This is the rigid-body law, a torque in body axes; the
formation version (precession_formation.py) applies the same torque as forces on the bodies.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tether_sim.analysis.torques import delta_v
from tether_sim.core.rigid import gravity_gradient as gg
from tether_sim.core.rigid.euler_angles import dcm_bi, euler_rates
from tether_sim.core.rigid.orbit import CircularOrbit
from tether_sim.core.rigid.precession import required_torque_body
from tether_sim.core.snapshot import Command, RigidBodySnapshot


# Gauss-Legendre 3-point nodes and weights on [0, 1].
_GL_NODES = 0.5 + 0.5 * np.sqrt(0.6) * np.array([-1.0, 0.0, 1.0])
_GL_WEIGHTS = np.array([5.0, 8.0, 5.0]) / 18.0


def hold_nodes(hold_s: float) -> tuple[np.ndarray, np.ndarray]:
    """Times into the hold and weights that average a smooth quantity over it (just t = 0 without a hold)."""
    if hold_s <= 0.0:
        return np.zeros(1), np.ones(1)
    return hold_s * _GL_NODES, _GL_WEIGHTS


def thruster_torque_body(A: float, C: float, mu: float, nu_dot: float, euler: np.ndarray, psi_dot: float,
                         position: np.ndarray) -> np.ndarray:
    """M_thrusters = M_req (eq 6.14) - M_gg (eq 4.31), body axes, for the CoM at inertial ``position``."""
    _, theta, psi = euler
    m_req = required_torque_body(A, C, nu_dot, theta, psi, psi_dot)
    X, Y, Z = dcm_bi(euler) @ position   # eq 4.30
    m_gg = gg.torque_body(mu, float(np.linalg.norm(position)), A, C, X, Y, Z)
    return np.subtract(m_req, m_gg)


@dataclass(frozen=True)
class PrecessionTorqueLaw:
    """Body-frame thruster torque for precession at orbit rate, for a plant with gravity gradient on.

    ``A``, ``C``: the body's inertias (kg m^2); ``orbit``: its circular orbit. A body-frame torque
    held while the body spins lags the ideal one by half a hold, and the open-loop law never
    corrects the resulting cone-angle drift; with ``hold_s`` > 0 the command is the average of the
    ideal torque over the hold, along the motion predicted with the Euler rates held (eq 4.36).
    """

    A: float
    C: float
    orbit: CircularOrbit
    hold_s: float = 0.0

    def torque(self, snapshot: RigidBodySnapshot) -> np.ndarray:
        rates = np.array(euler_rates(snapshot.euler_313[1], snapshot.euler_313[2], *snapshot.omega_body))
        o = self.orbit
        return sum(w * thruster_torque_body(self.A, self.C, o.mu_m3_s2, o.mean_motion, snapshot.euler_313 + rates * tau,
                                            rates[2], o.position(snapshot.t + tau))
                   for tau, w in zip(*hold_nodes(self.hold_s)))

    def command(self, snapshot: RigidBodySnapshot) -> Command:
        return Command(torque=self.torque(snapshot))


@dataclass
class DeltaVLedger:
    """Running thruster delta-V of held torques by eq 6.16 (thrust at the rim of a disk r_disk_m, m_disk_kg)."""

    r_disk_m: float
    m_disk_kg: float
    total_m_s: float = 0.0

    def add(self, command: Command, dt_s: float) -> float:
        """Book one control interval; returns its delta-V (m/s)."""
        dv = 0.0 if command.torque is None else float(delta_v(np.linalg.norm(command.torque), dt_s, self.r_disk_m, self.m_disk_kg))
        self.total_m_s += dv
        return dv
