"""Fixed-step RK4, the reference integrator of listing F.3, for any batched f(t, y)."""
from typing import Callable

import numpy as np

Derivative = Callable[[float, np.ndarray], np.ndarray]

# The weights rk4_step gives its four derivative calls, in call order: a force held for each
# call delivers the impulse h * sum(w_s F_s) over the step.
RK4_WEIGHTS = (1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0)


def rk4_step(f: Derivative, t: float, y: np.ndarray, h: float) -> np.ndarray:
    """One classical fourth-order Runge-Kutta step of size h."""
    k1 = f(t, y)
    k2 = f(t + 0.5 * h, y + (0.5 * h) * k1)
    k3 = f(t + 0.5 * h, y + (0.5 * h) * k2)
    k4 = f(t + h, y + h * k3)
    return y + (h / 6.0) * (k1 + 2.0 * (k2 + k3) + k4)
