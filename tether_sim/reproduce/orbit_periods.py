"""Two-body orbit periods of free-flying bodies (section 5.3.1, appendix D)."""
import numpy as np

from ..core.constants import MU_EARTH


def orbital_energy(r: np.ndarray, v: np.ndarray, mu: float = MU_EARTH) -> np.ndarray:
    """E = V^2 / 2 - mu / R per unit mass, for positions and velocities (..., 3) (eq D.11)."""
    return 0.5 * np.vecdot(v, v) - mu / np.linalg.norm(r, axis=-1)


def period_from_state(r: np.ndarray, v: np.ndarray, mu: float = MU_EARTH) -> np.ndarray:
    """P = 2 pi mu (-2 E)^(-3/2) from each body's position and velocity (eq D.10)."""
    return 2.0 * np.pi * mu * (-2.0 * orbital_energy(r, v, mu)) ** -1.5


def lp_energy_difference(orbit_radius_m: float, rho_m: float, cone_angle: float, mu: float = MU_EARTH) -> float:
    """E_1 - E_2 = -mu rho^2 / (4 X^3) (cos^2 beta + 1/2) to second order in rho / X (eqs 5.70, D.21)."""
    return -0.25 * mu / orbit_radius_m ** 3 * rho_m ** 2 * (np.cos(cone_angle) ** 2 + 0.5)


def lp_period_difference(orbit_radius_m: float, rho_m: float, cone_angle: float, mu: float = MU_EARTH) -> float:
    """P_2 - P_1 = 2 pi mu ((-2E)^(-3/2) - (-2(E + dE))^(-3/2)), E the reference orbit's (eq 5.71)."""
    e = -0.5 * mu / orbit_radius_m
    de = lp_energy_difference(orbit_radius_m, rho_m, cone_angle, mu)
    return 2.0 * np.pi * mu * ((-2.0 * e) ** -1.5 - (-2.0 * (e + de)) ** -1.5)
