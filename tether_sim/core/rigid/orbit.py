"""The circular reference orbit of chapter IV, in the inertial i-j plane (eq 4.29).

The body sits at R e_r with e_r = (-sin nu, cos nu, 0) and nu = nu0 + nu_dot t, so the orbit
runs counter-clockwise about k. Constants are those of listing F.1 and Table 4.1 (3,000 km
altitude -> R = 9,378,145 m).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from tether_sim.core.constants import MU_EARTH_F1 as MU_EARTH_M3_S2
from tether_sim.core.constants import R_EARTH_F1 as EARTH_RADIUS_M


@dataclass(frozen=True)
class CircularOrbit:
    radius_m: float
    mu_m3_s2: float = MU_EARTH_M3_S2
    nu0_rad: float = 0.0

    @property
    def mean_motion(self) -> float:
        """nu_dot = sqrt(mu / R^3), rad/s (listing F.1)."""
        return math.sqrt(self.mu_m3_s2 / self.radius_m ** 3)

    @property
    def period_s(self) -> float:
        return 2.0 * math.pi / self.mean_motion

    def nu(self, t):
        return self.nu0_rad + self.mean_motion * np.asarray(t, dtype=float)

    def position(self, t) -> np.ndarray:
        """Inertial position (..., 3) of the body's centre of mass, eq 4.29."""
        nu = self.nu(t)
        return self.radius_m * np.stack([-np.sin(nu), np.cos(nu), np.zeros_like(nu)], axis=-1)

    def velocity(self, t) -> np.ndarray:
        nu = self.nu(t)
        speed = self.radius_m * self.mean_motion
        return speed * np.stack([-np.cos(nu), -np.sin(nu), np.zeros_like(nu)], axis=-1)
