"""Semi-rigid body: the rigid body with three damped rotors on its principal axes (section 4.3).

Each rotor has axial inertia D and transverse inertia J, spins relative to the body at sigma_i
and is dragged by viscous damping mu_d (N m s). State, in the order of listing F.1:
x = (phi, theta, psi, w1, w2, w3, sigma1, sigma2, sigma3).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tether_sim.core.rigid.euler_angles import euler_rates


@dataclass(frozen=True)
class SemiRigidBody:
    A: float       # main body transverse inertia, kg m^2 (eq 4.1)
    C: float       # main body axial inertia, kg m^2
    D: float       # rotor axial (major) inertia, kg m^2
    J: float       # rotor transverse (minor) inertia, kg m^2
    mu_d: float    # rotor viscous damping, N m s

    n_states = 9

    def derivatives(self, x, M) -> list[float]:
        """x_dot for body-frame torque M on the whole system: eqs 4.60-4.66.

        The rotor equations are 4.57-4.59, D (sigma_dot + omega_dot) = -mu_d sigma: damping opposes
        the relative spin (eq 4.54-4.56 print the sign of the reaction on the body instead).
        """
        _, theta, psi, w1, w2, w3, s1, s2, s3 = x
        A, C, D, mu_d = self.A, self.C, self.D, self.mu_d
        At, Ct = A + 2.0 * self.J, C + 2.0 * self.J
        w1_dot = (M[0] + (A - C) * w2 * w3 + D * (w3 * s2 - w2 * s3) + mu_d * s1) / At
        w2_dot = (M[1] + (C - A) * w1 * w3 + D * (w1 * s3 - w3 * s1) + mu_d * s2) / At
        w3_dot = (M[2] + D * (w2 * s1 - w1 * s2) + mu_d * s3) / Ct
        relax = mu_d / D
        return [*euler_rates(theta, psi, w1, w2, w3), w1_dot, w2_dot, w3_dot,
                -w1_dot - relax * s1, -w2_dot - relax * s2, -w3_dot - relax * s3]

    def angular_momentum_body(self, x: np.ndarray) -> np.ndarray:
        """System H in body axes, eq 4.51; ``x`` is (n, 9), returns (n, 3)."""
        w, s = x[:, 3:6], x[:, 6:9]
        diag = np.array([self.A, self.A, self.C]) + self.D + 2.0 * self.J
        return w * diag + self.D * s

    def kinetic_energy(self, x: np.ndarray) -> np.ndarray:
        """Body plus rotors, eq 4.69."""
        w, s = x[:, 3:6], x[:, 6:9]
        body = 0.5 * np.sum(w ** 2 * np.array([self.A, self.A, self.C]), axis=1)
        return body + self.J * np.sum(w ** 2, axis=1) + 0.5 * self.D * np.sum((w + s) ** 2, axis=1)

    def rotor_rates(self, x: np.ndarray) -> np.ndarray:
        return x[:, 6:9]

    def initial_state(self, euler0: np.ndarray, omega0: np.ndarray, sigma0=(0.0, 0.0, 0.0)) -> np.ndarray:
        return np.concatenate([euler0, omega0, sigma0])

    def damping_rates(self) -> np.ndarray:
        """Decay rates (1/s) of the rotor modes, mu_d (1/D + 1/(I_k + 2J)): the stiff part of 4.60-4.65."""
        return self.mu_d * (1.0 / self.D + 1.0 / (np.array([self.A, self.A, self.C]) + 2.0 * self.J))
