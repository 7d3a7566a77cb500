"""Equations of motion of N point masses joined by tethers, batched over scenarios (section 5.2.4).

The state of a batch of B scenarios is one array y of shape (B, 2, N, 3): y[:, 0] inertial
positions R_i (m), y[:, 1] inertial velocities V_i (m/s) (the eq 5.31 state, regrouped so
that whole-array arithmetic serves every body at once). All scenarios of a batch share the
topology and the models; masses, stiffness, damping and unstretched lengths may differ.
"""
from dataclasses import dataclass
import numpy as np

from .constants import MU_EARTH
from .gravity import j2_seed_eq_6_5, j2_textbook, point_mass
from .tethers import TetherLaw

J2_FORMS = {'textbook': j2_textbook, 'seed_eq_6_5': j2_seed_eq_6_5}


@dataclass
class TetherKinematics:
    """rho_ij, rho_dot_ij and tension for every tether (eqs 5.50-5.52), arrays (B, T)."""

    vector: np.ndarray   # (B, T, 3) r_ij = R_j - R_i
    length: np.ndarray
    rate: np.ndarray
    tension: np.ndarray


class FormationDynamics:
    """f(y) for eqs 5.45-5.59, with the gravity and tether terms chosen at construction.

    masses: (B, N) kg; pairs: (T, 2); law: per-tether models; stiffness, damping: (B, T).
    Unstretched lengths are passed to every call since reels change them during a run.
    """

    def __init__(self, masses, pairs, law: TetherLaw, stiffness, damping,
                 j2: str | None = None, mu: float = MU_EARTH):
        self.masses = np.atleast_2d(np.asarray(masses, float))
        self.pairs = np.asarray(pairs, int).reshape(-1, 2)
        n = self.masses.shape[1]
        incidence = np.zeros((len(self.pairs), n))
        incidence[np.arange(len(self.pairs)), self.pairs[:, 1]] += 1.0
        incidence[np.arange(len(self.pairs)), self.pairs[:, 0]] -= 1.0
        self.incidence = incidence
        # Tension tau pulls body i toward j: F_i = +tau u_ij, F_j = -tau u_ij.
        self._force_to_accel = -incidence.T[None] / self.masses[:, :, None]
        self.stiffness = np.atleast_2d(np.asarray(stiffness, float))
        self.damping = np.atleast_2d(np.asarray(damping, float))
        self.law, self.j2_form = law, j2   # kept so a batch can be stacked from single setups
        self._tension = law.tension_function()
        self.mu = mu
        if j2 is not None and j2 not in J2_FORMS:
            raise ValueError(f'J2 form {j2!r} is not one of {tuple(J2_FORMS)}')
        self._j2 = J2_FORMS[j2] if j2 else None
        self.has_tethers = len(self.pairs) > 0

    def tethers(self, y: np.ndarray, rho_o: np.ndarray) -> TetherKinematics:
        r, v = y[:, 0], y[:, 1]
        d = self.incidence @ r
        dv = self.incidence @ v
        length = np.sqrt(np.vecdot(d, d))
        rate = np.vecdot(d, dv) / length
        tension = self._tension(length, rate, rho_o, self.stiffness, self.damping)
        return TetherKinematics(d, length, rate, tension)

    def gravity(self, r: np.ndarray) -> np.ndarray:
        a = point_mass(r, self.mu)
        if self._j2 is not None:
            a += self._j2(r, self.mu)
        return a

    def derivative(self, y: np.ndarray, rho_o: np.ndarray, thrust: np.ndarray | None = None,
                   kinematics: TetherKinematics | None = None) -> np.ndarray:
        """dy/dt for the batch; thrust (B, N, 3) in N, held over the call.

        ``kinematics``: this y's tethers(y, rho_o), when the caller has already computed them
        (stage-evaluated control laws read them first).
        """
        r, v = y[:, 0], y[:, 1]
        a = self.gravity(r)
        if self.has_tethers:
            k = kinematics if kinematics is not None else self.tethers(y, rho_o)
            a += self._force_to_accel @ (k.vector * (k.tension / k.length)[..., None])
        if thrust is not None:
            a += thrust / self.masses[:, :, None]
        out = np.empty_like(y)
        out[:, 0] = v
        out[:, 1] = a
        return out

