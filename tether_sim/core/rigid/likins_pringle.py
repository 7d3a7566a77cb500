"""Conical Likins-Pringle relative equilibria of an axisymmetric body (section 4.1.4, appendix A).

The symmetry axis keeps a fixed cone angle theta from the orbit normal and precesses with the
orbit (phi_dot = nu_dot, theta_dot = 0, eqs 4.38-4.39) when the spin rate obeys eq 4.40.
"""
from __future__ import annotations

import numpy as np


def spin_ratio(theta_rad, C_over_A):
    """Spin-to-orbit rate ratio psi_dot / nu_dot = 4 cos(theta) (1 / (C/A) - 1), eq 4.41 (A.15)."""
    return 4.0 * np.cos(theta_rad) * (1.0 / C_over_A - 1.0)


def precessing_euler_rates(nu_dot: float, spin_ratio_value: float) -> np.ndarray:
    """(phi_dot, theta_dot, psi_dot) for precession at orbit rate with psi_dot = SR nu_dot (4.38, 4.39, A.11).

    With SR from eq 4.41 this is the Likins-Pringle start (4.40); with any other SR it is the
    start of the required-torque runs of section 6.3.2.
    """
    return np.array([nu_dot, 0.0, spin_ratio_value * nu_dot])
