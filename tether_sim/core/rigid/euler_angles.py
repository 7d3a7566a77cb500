"""3-1-3 Euler angles of the body frame with respect to the inertial frame (section 4.1.1).

phi rotates the inertial frame about k to the a-frame (a1 is the line of nodes), theta tilts
about a1, psi spins about b3. theta is the cone angle of the symmetry axis b3 from the orbit
normal k; theta = 0 or pi is singular in eq 4.36.
"""
from __future__ import annotations

import math

import numpy as np

from tether_sim.core.quaternions import quaternion


def dcm_bi(euler: np.ndarray) -> np.ndarray:
    """C^bi = R3(psi) R1(theta) R3(phi), eqs 4.5 and 4.7: body components = C^bi @ inertial.

    ``euler`` is (..., 3) (phi, theta, psi); returns (..., 3, 3).
    """
    euler = np.asarray(euler, dtype=float)
    sf, cf = np.sin(euler[..., 0]), np.cos(euler[..., 0])
    st, ct = np.sin(euler[..., 1]), np.cos(euler[..., 1])
    sp, cp = np.sin(euler[..., 2]), np.cos(euler[..., 2])
    return np.stack([
        np.stack([cp * cf - ct * sp * sf, cp * sf + ct * sp * cf, sp * st], axis=-1),
        np.stack([-sp * cf - ct * cp * sf, -sp * sf + ct * cp * cf, cp * st], axis=-1),
        np.stack([st * sf, -st * cf, ct], axis=-1),
    ], axis=-2)


def euler_313(c_bi: np.ndarray) -> np.ndarray:
    """(phi, theta, psi) of a direction cosine matrix C^bi: the inverse of :func:`dcm_bi` for 0 < theta < pi."""
    return np.array([math.atan2(c_bi[2, 0], -c_bi[2, 1]), math.acos(max(-1.0, min(1.0, c_bi[2, 2]))),
                     math.atan2(c_bi[0, 2], c_bi[1, 2])])


def body_rates(euler: np.ndarray, euler_rates: np.ndarray) -> np.ndarray:
    """Body-frame inertial angular velocity from Euler angle rates, eq 4.28 (omega = K eps_dot, 4.34)."""
    _, theta, psi = euler
    phi_dot, theta_dot, psi_dot = euler_rates
    st, ct = math.sin(theta), math.cos(theta)
    sp, cp = math.sin(psi), math.cos(psi)
    return np.array([
        phi_dot * sp * st + theta_dot * cp,
        phi_dot * cp * st - theta_dot * sp,
        phi_dot * ct + psi_dot,
    ])


def euler_rates(theta: float, psi: float, w1: float, w2: float, w3: float) -> tuple[float, float, float]:
    """Orientation equations of motion, eq 4.36 (eps_dot = K^-1 omega, 4.35); singular at sin(theta) = 0.

    Scalar in, scalar out: this sits inside the integrator's right-hand side.
    """
    st, ct = math.sin(theta), math.cos(theta)
    sp, cp = math.sin(psi), math.cos(psi)
    along_nodes_normal = (sp * w1 + cp * w2) / st
    return along_nodes_normal, cp * w1 - sp * w2, w3 - ct * along_nodes_normal


def quaternion_ib(euler: np.ndarray) -> np.ndarray:
    """Quaternion (x, y, z, w) of the rotation body -> inertial, i.e. of C^ib = (C^bi)^T (eq 4.9)."""
    return np.array(quaternion(dcm_bi(euler).T))


def b3_in_orbit_frame(euler: np.ndarray, nu: np.ndarray) -> np.ndarray:
    """Symmetry axis b3 in the orbit frame (e_nu, e_r, e_3), exactly as listing F.1 writes it.

    e_r = (-sin nu, cos nu, 0) points from the Earth to the body (eq 4.29), e_3 = k is the orbit
    normal and e_nu = e_r x e_3. ``euler`` is (n, 3), ``nu`` is (n,); returns (n, 3).
    """
    phi, theta = euler[:, 0], euler[:, 1]
    st = np.sin(theta)
    return np.column_stack([-st * np.sin(nu - phi), -st * np.cos(nu - phi), np.cos(theta)])
