"""One formation scenario advanced one control interval at a time, commands held in between.

This is the single step function behind every way of running: the offline runner calls it in
a loop with in-process control laws; the simulator node calls it once per lockstep step with
commands received over ROS; the batch integrator of the sweep tool shares its dynamics.
"""
from dataclasses import dataclass

import numpy as np

from . import health
from .command_guard import CommandGuard
from .formation import FormationDynamics
from .integrators import rk4_step
from .snapshot import Command, FormationSnapshot
from .timebase import step_time
from .topology import Topology


@dataclass(frozen=True)
class FormationSetup:
    """Everything a formation run needs, in SI units, resolved from a validated scenario."""

    topology: Topology
    masses: np.ndarray            # (N,) kg
    dynamics: FormationDynamics
    unstretched_length: np.ndarray  # (T,) m at t = 0
    initial_state: np.ndarray     # (2, N, 3)
    dt: float                     # integrator step, s
    control_dt: float             # control interval, s (an integer multiple of dt)
    n_steps: int                  # control intervals in the run
    cone_angle: float             # beta_o, rad: defines the strobo frame (eq 5.68)
    nu_dot: float                 # reference orbit rate, rad/s
    thrust_limit_n: float = np.inf
    max_stretch_ratio: float = np.inf   # a tether longer than this times rho_o ends the run


class FormationSimulation:
    """State, time and actuator bookkeeping of one formation run (a batch of one)."""

    def __init__(self, setup: FormationSetup, guard: CommandGuard | None = None):
        self.setup = setup
        self.guard = guard or CommandGuard()
        self.dynamics = setup.dynamics
        self.substeps = int(round(setup.control_dt / setup.dt))
        self.reset()

    def reset(self) -> None:
        s = self.setup
        self.y = s.initial_state[None].copy()
        self.rho_o = s.unstretched_length[None].copy()
        self.step = 0
        self.t = 0.0
        self.applied_thrust = np.zeros((s.masses.size, 3))

    @property
    def done(self) -> bool:
        return self.step >= self.setup.n_steps

    @property
    def control_dt(self) -> float:
        return self.setup.control_dt

    @property
    def body_names(self) -> tuple[str, ...]:
        return self.setup.topology.body_names

    @property
    def tether_names(self) -> tuple[str, ...]:
        return self.setup.topology.tether_names

    def snapshot(self) -> FormationSnapshot:
        k = self.dynamics.tethers(self.y, self.rho_o)
        top = self.setup.topology
        return FormationSnapshot(
            step=self.step, t=self.t, body_names=top.body_names, tether_names=top.tether_names,
            tether_pairs=top.pairs, masses=self.setup.masses,
            position=self.y[0, 0].copy(), velocity=self.y[0, 1].copy(),
            tether_length=k.length[0], tether_rate=k.rate[0], tether_tension=k.tension[0],
            tether_slack=k.length[0] < self.rho_o[0], unstretched_length=self.rho_o[0].copy())

    def apply(self, commands) -> None:
        """Take the commands for the coming intervals (one Command, a list, a dict, or None).

        Thrusts of all commands add up per body and each body's total is clamped to the
        actuator limit; reel set-points are adopted. Malformed values are rejected by the
        command guard, which counts them (``self.guard.counts``).
        """
        n = self.setup.masses.size
        thrust = np.zeros((n, 3))
        for c in _as_list(commands):
            if c.thrust is not None and (t := self.guard.thrust(c.thrust, n)) is not None:
                thrust += t
            if c.unstretched_length is not None:
                self.rho_o[0] = self.guard.unstretched_length(c.unstretched_length, self.rho_o[0])
        self.applied_thrust = self.guard.clamp(thrust, self.setup.thrust_limit_n)

    def advance(self) -> FormationSnapshot:
        """Integrate one control interval holding the applied commands (zero-order hold)."""
        thrust = self.applied_thrust[None] if self.applied_thrust.any() else None
        rho_o = self.rho_o
        f = lambda t, y: self.dynamics.derivative(y, rho_o, thrust)  # noqa: E731
        h = self.setup.dt
        y = self.y
        for i in range(self.substeps):
            y = rk4_step(f, self.t + i * h, y, h)
        self.y = y
        self.step += 1
        self.t = step_time(self.step, self.setup.control_dt)
        snap = self.snapshot()
        health.check(self.t, y[0], snap.tether_length, snap.unstretched_length, self.body_names,
                     self.tether_names, self.setup.max_stretch_ratio, self._likely_cause)
        return snap

    def _likely_cause(self) -> str:
        d = self.dynamics
        return health.likely_cause(d.stiffness[0], self.setup.masses, self.setup.topology.pairs,
                                   self.tether_names, self.setup.dt)


def _as_list(commands) -> list[Command]:
    if commands is None:
        return []
    if isinstance(commands, Command):
        return [commands]
    if isinstance(commands, dict):
        return list(commands.values())
    return list(commands)
