"""Torque that makes an axisymmetric body precess about the orbit normal at orbit rate (section 6.3.1).

M_req = Omega_p x H with Omega_p = nu_dot e_3 (eqs 6.6-6.7), with H from the desired motion
phi_dot = nu_dot, theta_dot = 0 (eq 6.11). Only the e_nu component survives (eq 6.8).
"""
from __future__ import annotations

import math


def required_torque_e_nu(A: float, C: float, nu_dot: float, theta: float, psi_dot: float) -> float:
    """e_nu component of the required torque, -nu_dot H_r (eq 6.13), N m.

    Eq 5.90 prints its negative, nu_dot H_r, as the magnitude for the spin-rate plot.
    """
    st, ct = math.sin(theta), math.cos(theta)
    H_r = -st * (C * psi_dot + C * ct * nu_dot) + A * ct * st * nu_dot
    return -nu_dot * H_r


def required_torque_body(A: float, C: float, nu_dot: float, theta: float, psi: float,
                         psi_dot: float) -> tuple[float, float, float]:
    """The required torque in body axes, eq 6.14 (C^be applied to 6.13)."""
    m = required_torque_e_nu(A, C, nu_dot, theta, psi_dot)
    return m * math.cos(psi), -m * math.sin(psi), 0.0
