"""Connection models between two bodies: what tension a tether carries (eqs 5.48-5.49, 5.80).

Each tether has its own model, stiffness, damping and unstretched length rho_o. Tension is
positive when the tether pulls its two bodies together.

- ``tension_only``: spring K (rho - rho_o) when rho >= rho_o (eq 5.48); the damper mu_d rho_dot
  acts only when also rho_dot > 0 (eq 5.49). A bungee cord.
- ``full_spring``: spring and damper act at every length, in compression too (section 5.3.3).
- ``quadratic``: K (rho - rho_o)^2 when rho >= rho_o (eq 5.80), damper as tension_only.
  K is then in N/m^2.
- ``none``: free flight; lengths are still reported as the distances between the bodies.

Damper law: ``equation`` is eq 5.49, force mu_d rho_dot along the unit vector. ``seed_code``
is listing F.3, which multiplies by rho where eq 5.49 divides by it, with rho in km: the
damping is scaled by (rho / 1 km)^2, i.e. 100 times at 10 km.
"""
from dataclasses import dataclass

import numpy as np

MODELS = ('tension_only', 'full_spring', 'quadratic', 'none')
DAMPER_LAWS = ('equation', 'seed_code')


@dataclass(frozen=True)
class TetherLaw:
    """Per-tether model choice, fixed for a run; numeric values live in arrays beside it."""

    models: tuple[str, ...]
    damper_law: str = 'equation'

    def __post_init__(self):
        for m in self.models:
            if m not in MODELS:
                raise ValueError(f'tether model {m!r} is not one of {MODELS}')
        if self.damper_law not in DAMPER_LAWS:
            raise ValueError(f'damper law {self.damper_law!r} is not one of {DAMPER_LAWS}')

    def tension_function(self):
        """Return tension(length, rate, rho_o, k, c) for arrays (..., T), specialised to the models.

        Building the function once keeps the per-stage work to the terms the run needs.
        """
        models = np.array(self.models)
        full = models == 'full_spring'
        quad = models == 'quadratic'
        active = (models != 'none').astype(float)
        any_quad, all_full, any_full = bool(quad.any()), bool(full.all()), bool(full.any())
        seed = self.damper_law == 'seed_code'

        def tension(length, rate, rho_o, k, c):
            s = length - rho_o
            spring = k * s * np.where(quad, s, 1.0) if any_quad else k * s
            c_eff = c * (length * 1e-3) ** 2 if seed else c
            if all_full:
                return (spring + c_eff * rate) * active
            taut = s >= 0.0
            if not any_full:   # the damper pulls only while stretching (eq 5.49)
                return (spring + c_eff * np.maximum(rate, 0.0)) * taut * active
            damper = c_eff * np.where(full, rate, np.maximum(rate, 0.0))
            return (spring + damper) * (taut | full) * active

        return tension
