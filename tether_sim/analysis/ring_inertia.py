"""Transverse moment of inertia of n point masses on a ring (appendix B)."""
from __future__ import annotations

import numpy as np


def ring_transverse_inertia(masses, radius_m: float, sigma_rad: float) -> float:
    """Eq B.2: sum_j m_j r^2 cos^2(sigma + (j - 1) 2 pi / n), about an in-plane axis at aspect sigma.

    Bodies evenly spaced on the ring; kg m^2.
    """
    m = np.asarray(masses, dtype=float)
    angles = sigma_rad + 2.0 * np.pi * np.arange(m.size) / m.size
    return float(np.sum(m * radius_m ** 2 * np.cos(angles) ** 2))


def equal_ring_transverse_inertia(n: int, mass_kg: float, radius_m: float) -> float:
    """Eq B.12: n m r^2 / 2 for n > 2 equal masses, independent of the aspect angle.

    For n = 2 the inertia is 2 m r^2 cos^2(sigma) (eq B.8) and has no aspect-free value.
    """
    if n <= 2:
        raise ValueError(f'n = {n}: a ring of fewer than 3 bodies has no aspect-independent transverse inertia (eq B.8)')
    return n * mass_kg * radius_m ** 2 / 2.0
