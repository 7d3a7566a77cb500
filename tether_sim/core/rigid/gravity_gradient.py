"""Gravity-gradient torque on an axisymmetric body in the circular orbit (eqs 4.30-4.31).

The rotors of the semi-rigid body add (D + 2J) times the identity to the inertia, which feels no
gravity-gradient torque, so A and C of the main body are all that enter.
"""
from __future__ import annotations

import math

import numpy as np


def orbit_position_body(R: float, nu: float, phi: float, theta: float, psi: float) -> tuple[float, float, float]:
    """Body-frame components (X, Y, Z) of the orbit position vector, eq 4.30 (C^bi applied to 4.29).

    Written as the angle-difference form of the printed expansion: nu - phi is the angle of the
    line of nodes from the radius vector.
    """
    d = nu - phi
    sd, cd = math.sin(d), math.cos(d)
    st, ct = math.sin(theta), math.cos(theta)
    sp, cp = math.sin(psi), math.cos(psi)
    return (R * (-sd * cp + cd * ct * sp),
            R * (sd * sp + cd * ct * cp),
            -R * st * cd)


def torque_body(mu: float, R: float, A: float, C: float, X: float, Y: float, Z: float) -> tuple[float, float, float]:
    """Gravity-gradient torque in body axes, eq 4.31: M = 3 mu / R^5 (R_b x I R_b)."""
    k = 3.0 * mu / R ** 5 * (C - A) * Z
    return k * Y, -k * X, 0.0


def potential(mu: float, R: float, A: float, C: float, Z: np.ndarray) -> np.ndarray:
    """Attitude-dependent part of the gravity potential, (3 mu / 2 R^5)(C - A) Z^2.

    Its attitude gradient is the torque of eq 4.31; it enters the modified (Jacobi) energy
    KE - nu_dot H_k + V, which is constant for the rigid body and falls with rotor damping.
    """
    return 1.5 * mu / R ** 5 * (C - A) * np.asarray(Z) ** 2
