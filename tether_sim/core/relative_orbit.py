"""A free-flying formation's reference relative orbit and the linear J2 relative dynamics.

The reference is the natural relative orbit the formation starts on: every body's initial state
propagated on its own two-body (Kepler) orbit, seen from the CoM of those orbits in the CoM's
orbit frame (e1 anti-nadir, e2 in-track, e3 orbit normal; eq 5.67). When the bodies start with
equal orbital energy (period matching, appendix C, eqs C.4-C.5) every body has the same period
and the relative orbit closes: L-P free flight at beta = 60 deg is Sabol's circular formation,
at 63.435 deg the projected circular one (section 5.3.1, eqs 5.72-5.74). It is exact for the
two-body problem, not linearised, so without J2 or drag a formation on it needs no thrust (the
Hill/C-W ellipse leaves a 5.8 km formation about 1e-5 m/s^2 off).

The design model of the formation-keeping law is the Schweighart-Sedwick linearisation with J2
(S. A. Schweighart and R. J. Sedwick, "High-Fidelity Linearized J2 Model for Satellite Formation
Flight", J. Guidance, Control, and Dynamics 25(6), 2002, with their s and c):
    x'' - 2 n c y' - (5 c^2 - 2) n^2 x = u_x,   y'' + 2 n c x' = u_y,   z'' + (3 c^2 - 2) n^2 z = u_z,
    s = 3 J2 R_E^2 / (8 r^2) (1 + 3 cos 2i),  c = sqrt(1 + s);
without J2 (s = 0) these are Hill's (Clohessy-Wiltshire) equations.
"""
import numpy as np

from . import kernel as compiled
from .constants import J2, MU_EARTH, R_EARTH
from .frames import cross, orbit_frame, to_frame


def j2_circular_mu(radius_m: float, mu: float = MU_EARTH) -> float:
    """The point-mass mu whose circular orbit at this radius is circular under J2 in the equator
    plane: there J2 pulls radially by 3/2 J2 mu R_E^2 / R^4 (gravity.j2_textbook at z = 0), so
    V^2 / R = mu_eff / R^2 with mu_eff = mu (1 + 3/2 J2 (R_E / R)^2). Its rate sqrt(mu_eff / R^3)
    is Schweighart and Sedwick's n c at i = 0."""
    return mu * (1.0 + 1.5 * J2 * (R_EARTH / radius_m) ** 2)


NEWTON_ITERATIONS = 12   # Kepler's equation at e < 0.1: converged to round-off in under 6


def kepler(r0: np.ndarray, v0: np.ndarray, dt, mu: float = MU_EARTH) -> tuple[np.ndarray, np.ndarray]:
    """Two-body positions and velocities (..., N, 3) dt seconds after (r0, v0) (N, 3), elliptic
    orbits; dt a number or an array (...) of times.

    Lagrange's f and g in the eccentric-anomaly difference E (R. H. Battin, *An Introduction to
    the Mathematics and Methods of Astrodynamics*, 1999, chapter 4): Kepler's equation
    M = E - (1 - r0/a) sin E + sigma0 / sqrt(a) (1 - cos E), solved for M reduced to one turn,
    so a month of orbits loses no precision. One time runs in the compiled kernel (the same
    formulas, 2 us against 190 here; the formation-keeping law asks at every command), to
    within a few ulp of :func:`kepler_reference`.
    """
    k = compiled.module()
    if k is None or np.ndim(dt) != 0:
        return kepler_reference(r0, v0, dt, mu)
    r0, v0 = np.ascontiguousarray(r0, float), np.ascontiguousarray(v0, float)
    r, v = np.empty_like(r0), np.empty_like(v0)
    k.kepler(r0, v0, float(dt), float(mu), NEWTON_ITERATIONS, r, v)
    return r, v


def kepler_reference(r0: np.ndarray, v0: np.ndarray, dt, mu: float = MU_EARTH) -> tuple[np.ndarray, np.ndarray]:
    """:func:`kepler` in numpy, for any shape of dt: the reference the kernel is tested against."""
    r0n = np.sqrt((r0 * r0).sum(axis=1))
    alpha = 2.0 / r0n - (v0 * v0).sum(axis=1) / mu          # 1 / a
    if (alpha <= 0.0).any():
        raise ValueError('a body is not on a bound orbit: no reference relative orbit')
    a = 1.0 / alpha
    sigma0 = (r0 * v0).sum(axis=1) / np.sqrt(mu)
    n = np.sqrt(mu * alpha ** 3)
    m = np.mod(n * np.asarray(dt, float)[..., None], 2.0 * np.pi)   # (..., N)
    ec, es = 1.0 - r0n * alpha, sigma0 * np.sqrt(alpha)      # e cos E0, e sin E0
    e = m.copy()
    for _ in range(NEWTON_ITERATIONS):
        s, c = np.sin(e), np.cos(e)
        e -= (e - ec * s + es * (1.0 - c) - m) / (1.0 - ec * c + es * s)
    s, c = np.sin(e), np.cos(e)
    r = a + (r0n - a) * c + sigma0 * np.sqrt(a) * s
    f = 1.0 - a / r0n * (1.0 - c)
    g = (m - e + s) / n                                      # dt - (E - sin E) / n, whole turns removed
    fdot = -np.sqrt(mu * a) / (r * r0n) * s
    gdot = 1.0 - a / r * (1.0 - c)
    return f[..., None] * r0 + g[..., None] * v0, fdot[..., None] * r0 + gdot[..., None] * v0


def hill_state(position: np.ndarray, velocity: np.ndarray, masses: np.ndarray):
    """Each body's position and velocity relative to the CoM in the CoM's orbit frame (..., N, 3)
    each, the velocity as seen in that rotating frame, and the frame C^ei (..., 3, 3) (eqs 5.63-5.67).
    One instant (N, 3) runs in the compiled kernel, to within a few ulp of :func:`hill_state_reference`."""
    k = compiled.module()
    if k is None or np.ndim(position) != 2:
        return hill_state_reference(position, velocity, masses)
    position, velocity = np.ascontiguousarray(position, float), np.ascontiguousarray(velocity, float)
    dr, dv, c = np.empty_like(position), np.empty_like(velocity), np.empty((3, 3))
    k.hill_state(position, velocity, np.ascontiguousarray(masses, float), dr, dv, c)
    return dr, dv, c


def hill_state_reference(position: np.ndarray, velocity: np.ndarray, masses: np.ndarray):
    """:func:`hill_state` in numpy, for any leading shape: the reference the kernel is tested against."""
    w = masses / masses.sum()
    r_c, v_c = np.einsum('n,...nk->...k', w, position), np.einsum('n,...nk->...k', w, velocity)
    c = orbit_frame(r_c, v_c)
    omega = cross(r_c, v_c) / (r_c * r_c).sum(axis=-1, keepdims=True)
    dr = position - r_c[..., None, :]
    dv = velocity - v_c[..., None, :] - cross(omega[..., None, :], dr)
    return to_frame(c, dr), to_frame(c, dv), c


class ReferenceRelativeOrbit:
    """The natural relative orbit of bodies that start at ``initial_state`` (2, N, 3): ``at(t)``
    gives their positions and velocities (N, 3) relative to the CoM in its orbit frame.

    ``rate``: the reference is run that many times faster than the two-body motion (1: the
    two-body orbit itself). Under J2 the relative motion turns slightly faster than the
    Keplerian orbit; the formation-keeping law picks the rate its design model holds cheapest
    (:func:`cheapest_rate`).
    """

    def __init__(self, initial_state: np.ndarray, masses: np.ndarray, mu: float = MU_EARTH, rate: float = 1.0):
        self.r0, self.v0 = np.array(initial_state[0]), np.array(initial_state[1])
        self.masses, self.mu, self.rate = np.asarray(masses, float), mu, rate
        energy = 0.5 * (self.v0 * self.v0).sum(axis=1) - mu / np.sqrt((self.r0 * self.r0).sum(axis=1))
        self.periods = 2.0 * np.pi * mu * (-2.0 * energy) ** -1.5

    @property
    def period_mismatch(self) -> float:
        """Largest relative difference of the bodies' periods: 0 for a closed relative orbit."""
        return float(np.ptp(self.periods) / self.periods.mean())

    def at(self, t) -> tuple[np.ndarray, np.ndarray]:
        """(N, 3) positions and velocities at time t, or (S, N, 3) for an array of S times."""
        r, v = kepler(self.r0, self.v0, self.rate * t, self.mu)
        dr, dv, _ = hill_state(r, v, self.masses)
        return dr, self.rate * dv

    def distance(self, t, position: np.ndarray, velocity: np.ndarray) -> np.ndarray:
        """|r - r_ref| (..., N) of bodies at (position, velocity) (..., N, 3) at times t (...)."""
        return np.linalg.norm(hill_state(position, velocity, self.masses)[0] - self.at(t)[0], axis=-1)

    def with_rate(self, rate: float) -> 'ReferenceRelativeOrbit':
        return ReferenceRelativeOrbit(np.stack([self.r0, self.v0]), self.masses, self.mu, rate)

    def one_orbit(self, samples: int = 720):
        """Positions, velocities and accelerations (samples, N, 3) over one period at rate 1; the
        derivatives are spectral (the orbit is periodic), exact to round-off for a closed one."""
        period = float(self.periods.mean())
        x, v = self.with_rate(1.0).at(np.arange(samples) * (period / samples))
        w = 2.0 * np.pi * np.fft.fftfreq(samples, d=period / samples)
        acc = np.real(np.fft.ifft(1j * w[:, None, None] * np.fft.fft(v, axis=0), axis=0))
        return period, x, v, acc


def schweighart_sedwick(radius_m: float, inclination_rad: float, j2: bool, mu: float = MU_EARTH) -> np.ndarray:
    """A (6, 6) of x' = A x, x = (x, y, z, x', y', z') in the orbit frame: the equations above."""
    n = np.sqrt(mu / radius_m ** 3)
    s = 3.0 * J2 * R_EARTH ** 2 / (8.0 * radius_m ** 2) * (1.0 + 3.0 * np.cos(2.0 * inclination_rad)) if j2 else 0.0
    c2 = 1.0 + s
    a = np.zeros((6, 6))
    a[0:3, 3:6] = np.eye(3)
    a[3, 0] = (5.0 * c2 - 2.0) * n ** 2
    a[3, 4] = 2.0 * n * np.sqrt(c2)
    a[4, 3] = -2.0 * n * np.sqrt(c2)
    a[5, 2] = -(3.0 * c2 - 2.0) * n ** 2
    return a


def holding_acceleration(orbit, a: np.ndarray, rate: float) -> np.ndarray:
    """u* = x'' - A x (samples, N, 3): what the linear dynamics A needs to follow the reference
    run at ``rate``, over one reference orbit (``ReferenceRelativeOrbit.one_orbit``'s samples)."""
    _, x, v, acc = orbit
    return rate * rate * acc - x @ a[3:, 0:3].T - rate * v @ a[3:, 3:].T


def cheapest_rate(orbit, a: np.ndarray) -> float:
    """The reference rate near 1 at which A needs the least mean |u*| summed over the bodies:
    1 for Hill's equations; ~1.0017 at 1.1 DU with J2 (the J2-faster relative motion)."""
    from scipy.optimize import minimize_scalar   # here: only the law's design needs scipy
    cost = lambda k: float(np.linalg.norm(holding_acceleration(orbit, a, k), axis=2).mean())  # noqa: E731
    return float(minimize_scalar(cost, bounds=(0.99, 1.01), method='bounded', options={'xatol': 1e-9}).x)


def formation_reference(initial_state: np.ndarray, masses: np.ndarray, mu: float, j2: bool):
    """The reference relative orbit a formation-keeping run holds, and the design model A.

    Without J2: the two-body relative orbit from ``initial_state`` at rate 1 and Hill's A. With J2:
    the two-body relative orbit in the mean equatorial J2 field (``j2_circular_mu``; a run should
    start there, ``initial_conditions.j2_circular``), run at the rate Schweighart-Sedwick's A holds
    cheapest (``cheapest_rate``), and that A, at the CoM's initial radius and inclination.
    """
    w = np.asarray(masses, float) / np.sum(masses)
    r_c, v_c = w @ initial_state[0], w @ initial_state[1]
    h = np.cross(r_c, v_c)
    radius, inclination = float(np.linalg.norm(r_c)), float(np.arccos(h[2] / np.linalg.norm(h)))
    a = schweighart_sedwick(radius, inclination, j2, mu)
    natural = ReferenceRelativeOrbit(initial_state, masses, j2_circular_mu(radius, mu) if j2 else mu)
    return (natural.with_rate(cheapest_rate(natural.one_orbit(), a)) if j2 else natural), a
