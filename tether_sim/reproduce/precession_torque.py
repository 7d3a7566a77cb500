"""Torques to precess a spinning rigid disk at the orbit rate, and the thrust that supplies them
(section 6.3, tables 6.3-6.6).

Small pure functions for the reproduce rows; the rigid-body branch's torque analysis is meant to
replace them once merged.
"""
import math


def ring_inertia(total_mass_kg: float, radius_m: float) -> tuple[float, float]:
    """(A, C) of equal point masses on a ring: C = m r^2 (eq 6.17), A = C / 2 (eq 6.18)."""
    c = total_mass_kg * radius_m ** 2
    return 0.5 * c, c


def required_torque(a: float, c: float, nu_dot: float, spin_rate_ratio: float, theta: float) -> float:
    """|M_req| about -e_nu for precession at nu_dot (eqs 6.8, 6.13):
    nu_dot {-sin(theta) (C psi_dot + C cos(theta) nu_dot) + A cos(theta) sin(theta) nu_dot}."""
    psi_dot = spin_rate_ratio * nu_dot
    s, co = math.sin(theta), math.cos(theta)
    return abs(nu_dot * (-s * (c * psi_dot + c * co * nu_dot) + a * co * s * nu_dot))


def gravity_gradient_torque(a: float, c: float, nu_dot: float, theta: float) -> float:
    """|M_gg| = 3 mu / R^3 (C - A) cos(theta) sin(theta) (eq 5.91), with mu / R^3 = nu_dot^2."""
    return 3.0 * nu_dot ** 2 * (c - a) * math.cos(theta) * math.sin(theta)


def delta_v_per_step(torque: float, dt: float, radius_m: float, mass_kg: float) -> float:
    """Delta-V of thrust at the disk's rim supplying the torque over one step (eqs 6.15-6.16)."""
    return torque * dt / (radius_m * mass_kg)
