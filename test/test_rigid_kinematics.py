"""3-1-3 kinematics, the orbit frame and the gravity-gradient torque against their definitions."""
import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from tether_sim.core.rigid import gravity_gradient as gg
from tether_sim.core.rigid.euler_angles import b3_in_orbit_frame, body_rates, dcm_bi, euler_rates, quaternion_ib
from scipy.spatial.transform import Rotation

angle = st.floats(-3.0, 3.0)
tilt = st.floats(0.1, 3.0)   # away from the sin(theta) = 0 singularity of eq 4.36


def R1(a):
    return np.array([[1, 0, 0], [0, math.cos(a), math.sin(a)], [0, -math.sin(a), math.cos(a)]])


def R3(a):
    return np.array([[math.cos(a), math.sin(a), 0], [-math.sin(a), math.cos(a), 0], [0, 0, 1]])


@given(angle, tilt, angle)
def test_dcm_is_the_product_of_elementary_rotations(phi, theta, psi):
    """Eq 4.7 is R3(psi) R1(theta) R3(phi) (eq 4.5)."""
    np.testing.assert_allclose(dcm_bi([phi, theta, psi]), R3(psi) @ R1(theta) @ R3(phi), atol=1e-14)


@given(angle, tilt, angle, st.floats(-1, 1), st.floats(-1, 1), st.floats(-1, 1))
def test_orientation_equations_invert_body_rates(phi, theta, psi, a, b, c):
    """Eq 4.36 is the inverse of eq 4.28."""
    w = body_rates(np.array([phi, theta, psi]), np.array([a, b, c]))
    np.testing.assert_allclose(euler_rates(theta, psi, *w), [a, b, c], atol=1e-9)


@given(angle, tilt, angle, st.floats(-1, 1), st.floats(-1, 1), st.floats(-1, 1))
def test_quaternion_rotates_body_components_to_inertial(phi, theta, psi, x, y, z):
    """quaternion_ib applied to body components gives C^ib v (eq 4.8)."""
    v = np.array([x, y, z])
    rotated = Rotation.from_quat(quaternion_ib([phi, theta, psi])).apply(v)
    np.testing.assert_allclose(rotated, dcm_bi([phi, theta, psi]).T @ v, atol=1e-12)


@given(angle, tilt, angle, angle)
def test_b3_orbit_components_are_projections_on_the_orbit_frame(phi, theta, psi, nu):
    """Listing F.1's b3_e = (b3 . e_nu, b3 . e_r, b3 . e_3) with e_r of eq 4.29 and e_nu = e_r x e_3."""
    b3 = dcm_bi([phi, theta, psi])[2]
    e_r = np.array([-math.sin(nu), math.cos(nu), 0.0])
    e_3 = np.array([0.0, 0.0, 1.0])
    expected = [b3 @ np.cross(e_r, e_3), b3 @ e_r, b3 @ e_3]
    np.testing.assert_allclose(b3_in_orbit_frame(np.array([[phi, theta, psi]]), np.array([nu]))[0], expected, atol=1e-14)


@settings(max_examples=50)
@given(angle, tilt, angle, angle)
def test_gravity_gradient_torque_is_3mu_over_R5_R_cross_IR(phi, theta, psi, nu):
    """Eq 4.31 from R_b = C^bi R_i (eq 4.30): M = 3 mu / R^5 R_b x (I R_b)."""
    mu, R, A, C = 3.986e14, 9.378145e6, 10.0, 50.0
    R_b = dcm_bi([phi, theta, psi]) @ (R * np.array([-math.sin(nu), math.cos(nu), 0.0]))
    XYZ = gg.orbit_position_body(R, nu, phi, theta, psi)
    np.testing.assert_allclose(XYZ, R_b, atol=1e-6)
    expected = 3 * mu / R ** 5 * np.cross(R_b, np.array([A, A, C]) * R_b)
    np.testing.assert_allclose(gg.torque_body(mu, R, A, C, *XYZ), expected, rtol=1e-10, atol=1e-16)
