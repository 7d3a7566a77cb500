"""Numerical health of a formation run: stop early, say where and why, keep what was computed.

A state that turns non-finite, or a tether stretched past ``max_stretch_ratio`` times its
unstretched length, ends the run with :class:`RunDiverged`. The likely cause is named: most
often an explicit step too long for the stiffest tether (RK4 is stable for omega dt < 2.78,
omega = sqrt(K (1/m_i + 1/m_j)) the tether's axial frequency; section 5.5.1's K_s = 2,000 at
dt = 1 s has omega dt = 4.5).
"""
import numpy as np

RK4_STABILITY_LIMIT = 2.78   # |lambda h| on the imaginary axis where classical RK4 stops being stable


class RunDiverged(RuntimeError):
    """The run cannot go on; ``t`` and ``where`` say when and what, the message says why."""

    def __init__(self, message: str, t: float, where: str):
        super().__init__(message)
        self.t, self.where = t, where


def axial_frequencies(stiffness: np.ndarray, masses: np.ndarray, pairs: np.ndarray) -> np.ndarray:
    """omega = sqrt(K (1/m_i + 1/m_j)) for each tether, rad/s (linear models)."""
    inv_mu = 1.0 / masses[pairs[:, 0]] + 1.0 / masses[pairs[:, 1]]
    return np.sqrt(np.maximum(stiffness, 0.0) * inv_mu)


def likely_cause(stiffness, masses, pairs, tether_names, dt: float) -> str:
    w = axial_frequencies(np.asarray(stiffness, float), np.asarray(masses, float), np.asarray(pairs))
    if len(w) and (w * dt).max() > RK4_STABILITY_LIMIT:
        k = int(np.argmax(w))
        return (f'likely cause: stiffness too high for the step: {tether_names[k]} has omega dt = '
                f'{w[k] * dt:.2f} > {RK4_STABILITY_LIMIT} (RK4 limit); use integrator.dt_s < '
                f'{RK4_STABILITY_LIMIT / w[k]:.3g} s or a softer tether')
    return 'likely cause: the formation broke up (a tether overstretched); check the set-up and commands'


def check(t: float, y: np.ndarray, length: np.ndarray, rho_o: np.ndarray, body_names, tether_names,
          max_stretch_ratio: float, cause) -> None:
    """Raise RunDiverged if the state (2, N, 3) is non-finite or a tether is past its limit."""
    bad = ~np.isfinite(y).all(axis=(0, 2))
    if bad.any():
        name = body_names[int(np.argmax(bad))]
        raise RunDiverged(f'state of {name} became non-finite at t = {t:g} s; {cause()}', t, name)
    over = length > max_stretch_ratio * np.maximum(rho_o, 1e-9)
    if over.any():
        k = int(np.argmax(length / np.maximum(rho_o, 1e-9)))
        raise RunDiverged(f'{tether_names[k]} stretched to {length[k]:.6g} m, {length[k] / rho_o[k]:.3g} '
                          f'times its unstretched length, at t = {t:g} s; {cause()}', t, tether_names[k])
