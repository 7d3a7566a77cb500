"""Axisymmetric rigid body: Euler's equations plus the 3-1-3 orientation equations (section 4.1).

State (eq 4.37): x = (phi, theta, psi, w1, w2, w3), angles in rad, body rates in rad/s.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tether_sim.core.rigid.euler_angles import euler_rates


@dataclass(frozen=True)
class RigidBody:
    """Principal inertias diag(A, A, C) about the centre of mass, eq 4.1 (kg m^2)."""

    A: float
    C: float

    n_states = 6

    def derivatives(self, x, M) -> list[float]:
        """x_dot for body-frame torque M (N m): eqs 4.20-4.22 and 4.36."""
        _, theta, psi, w1, w2, w3 = x
        A, C = self.A, self.C
        return [*euler_rates(theta, psi, w1, w2, w3),
                M[0] / A + (A - C) / A * w2 * w3,
                M[1] / A + (C - A) / A * w1 * w3,
                M[2] / C]

    def angular_momentum_body(self, x: np.ndarray) -> np.ndarray:
        """H = I omega in body axes, eq 4.13; ``x`` is (n, 6), returns (n, 3)."""
        return x[:, 3:6] * np.array([self.A, self.A, self.C])

    def kinetic_energy(self, x: np.ndarray) -> np.ndarray:
        """KE = omega . I omega / 2, eq 4.68."""
        return 0.5 * np.sum(x[:, 3:6] * self.angular_momentum_body(x), axis=1)

    def rotor_rates(self, x: np.ndarray) -> np.ndarray:
        return np.zeros((len(x), 0))

    def initial_state(self, euler0: np.ndarray, omega0: np.ndarray) -> np.ndarray:
        return np.concatenate([euler0, omega0])
