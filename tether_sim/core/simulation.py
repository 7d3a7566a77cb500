"""One formation scenario advanced one control interval at a time, commands held in between.

This is the single step function behind every way of running: the offline runner calls it in
a loop with in-process control laws; the simulator node calls it once per lockstep step with
commands received over ROS; the batch integrator of the sweep tool shares its dynamics.
"""
import itertools
from dataclasses import dataclass

import numpy as np

from . import health
from .command_guard import CommandGuard
from .formation import HEALTHY, FormationDynamics
from .integrators import RK4_WEIGHTS, rk4_step
from .lumped import LumpedTetherDynamics
from .plant import Plant
from .snapshot import FormationSnapshot, as_command_list
from .timebase import step_time
from .topology import Topology


@dataclass(frozen=True)
class FormationSetup:
    """Everything a formation run needs, in SI units, resolved from a validated scenario."""

    topology: Topology
    masses: np.ndarray            # (N,) kg
    dynamics: FormationDynamics | LumpedTetherDynamics
    unstretched_length: np.ndarray  # (T,) m at t = 0
    initial_state: np.ndarray     # (2, N, 3); with beads (2, N + T beads, 3), end bodies first
    dt: float                     # integrator step, s
    control_dt: float             # control interval, s (an integer multiple of dt)
    n_steps: int                  # control intervals in the run
    cone_angle: float             # beta_o, rad: defines the strobo frame (eq 5.68)
    nu_dot: float                 # reference orbit rate, rad/s
    thrust_limit_n: float = np.inf
    max_stretch_ratio: float = np.inf   # a tether longer than this times rho_o ends the run
    integrator: str = 'rk4'       # or, with beads, 'verlet', 'implicit_midpoint' (LumpedTetherDynamics.NAME_interval)
    plant: Plant | None = None    # sensor and thruster models (None: the laws see the true state, exact force)


class FormationSimulation:
    """State, time and actuator bookkeeping of one formation run (a batch of one)."""

    def __init__(self, setup: FormationSetup, guard: CommandGuard | None = None):
        self.setup = setup
        self.guard = guard or CommandGuard()
        self.dynamics = setup.dynamics
        self.substeps = int(round(setup.control_dt / setup.dt))
        k = self.dynamics.kernel   # the kernel's rk4, or the reference with the same arguments
        self._rk4 = self.dynamics.rk4_interval if k is None else k.rk4
        if setup.integrator != 'rk4':   # same arguments; the validator allows them with beads only
            self._rk4 = getattr(self.dynamics, f'{setup.integrator}_interval')
        self._kin_shape = (4, 1, len(setup.topology.pairs))
        top = setup.topology
        if isinstance(self.dynamics, LumpedTetherDynamics):   # the beads stay inside: snapshots show end bodies
            self._ends = top.n_bodies
            self._point_names = self.dynamics.point_names(top.body_names, top.tether_names)
            self._spring_names = self.dynamics.segment_names(top.tether_names)
        else:
            self._ends, self._point_names, self._spring_names = None, top.body_names, top.tether_names
        self.reset()

    def reset(self) -> None:
        s = self.setup
        self.y = s.initial_state[None].copy()
        self.rho_o = s.unstretched_length[None].copy()
        self.step = 0
        self.t = 0.0
        self._zero_thrust = np.zeros((s.masses.size, 3))
        self._zero_thrust.flags.writeable = False
        self.applied_thrust = self._zero_thrust
        self._held_thrust = None   # applied_thrust[None] while a command gives thrust, else None
        plant, n = s.plant, s.masses.size
        self.sensors = None if plant is None else plant.make_sensors(n)   # the runner's measured snapshot
        self.thrusters = None if plant is None else plant.make_thrusters(n, s.control_dt)
        self.reels = None if plant is None else plant.make_reels(len(s.topology.pairs), s.control_dt)

    @property
    def done(self) -> bool:
        return self.step >= self.setup.n_steps

    @property
    def applied(self) -> np.ndarray:
        """What the actuators deliver over the current interval (every simulation's name for it)."""
        return self.applied_thrust

    @property
    def control_dt(self) -> float:
        return self.setup.control_dt

    @property
    def n_steps(self) -> int:
        return self.setup.n_steps

    @property
    def body_names(self) -> tuple[str, ...]:
        return self.setup.topology.body_names

    @property
    def tether_names(self) -> tuple[str, ...]:
        return self.setup.topology.tether_names

    def snapshot(self) -> FormationSnapshot:
        return self._snapshot_of(*self._interval(None, 0.0, 0, np.inf)[1:])   # 0 steps: a copy

    def _interval(self, thrust, h: float, substeps: int, max_stretch: float):
        """(status, y, kin, slack): ``substeps`` RK4 steps from self.y into fresh arrays, the
        tether kinematics (4, 1, T) and slack flags (1, T) of the result (rk4_interval)."""
        y, kin = np.empty_like(self.y), np.empty(self._kin_shape)
        slack = np.empty(self._kin_shape[1:], bool)
        return self._rk4(self.y, self.rho_o, thrust, h, substeps, y, kin, slack, max_stretch), y, kin, slack

    def _snapshot_of(self, y, kin, slack) -> FormationSnapshot:
        """The snapshot at the current step and time; its arrays are views of y, kin, slack."""
        top, n = self.setup.topology, self._ends
        return FormationSnapshot.of_fields(
            self.step, self.t, top.body_names, top.tether_names, top.pairs, self.setup.masses,
            y[0, 0, :n], y[0, 1, :n], kin[0, 0], kin[1, 0], kin[2, 0], slack[0], kin[3, 0], self._beads_of(y))

    def _beads_of(self, y) -> np.ndarray | None:
        """The bead positions (T, beads, 3) of state y with lumped-mass tethers, else None."""
        return None if self._ends is None else self.dynamics.bead_positions(y)[0]

    def _snapshot_at(self, t: float, y: np.ndarray, rho_o: np.ndarray, k=None) -> FormationSnapshot:
        """The snapshot of state y (1, 2, N, 3) with reels rho_o (1, T); arrays are views of y."""
        k = self.dynamics.tethers(y, rho_o) if k is None else k
        top, n = self.setup.topology, self._ends
        return FormationSnapshot(
            step=self.step, t=t, body_names=top.body_names, tether_names=top.tether_names,
            tether_pairs=top.pairs, masses=self.setup.masses,
            position=y[0, 0, :n], velocity=y[0, 1, :n],
            tether_length=k.length[0], tether_rate=k.rate[0], tether_tension=k.tension[0],
            tether_slack=k.length[0] < rho_o[0], unstretched_length=rho_o[0], bead_position=self._beads_of(y))

    def _combine(self, commands) -> tuple[np.ndarray | None, np.ndarray | None]:
        """Per-body thrust (N, 3) of all commands, clamped to the actuator limit (None when no
        command gives thrust), and the reel set-points (T,) of the last command that gives
        any, else None; malformed values are rejected by the command guard, which counts them
        (``self.guard.counts``)."""
        n, limit = self.setup.masses.size, self.setup.thrust_limit_n
        thrusts, lengths = [], None
        for c in as_command_list(commands):
            if c.thrust is not None and (t := self.guard.thrust(c.thrust, n)) is not None:
                thrusts.append(t)
            if c.unstretched_length is not None:
                lengths = self.guard.unstretched_length(c.unstretched_length,
                                                        self.rho_o[0] if lengths is None else lengths)
        if not thrusts:
            return None, lengths
        return self.guard.clamp(sum(thrusts[1:], thrusts[0]), limit), lengths

    def apply(self, commands) -> None:
        """Take the commands for the coming intervals (one Command, a list, a dict, or None).

        Thrusts of all commands add up per body and each body's total is clamped to the
        actuator limit; reel set-points are adopted (see ``_combine``). With thruster models
        (``setup.plant``) the total is what the thrusters are commanded, and ``applied`` what
        they deliver (pulse modulation, latency, misalignment, noise, failures:
        ``core.plant.thrusters``); with reel models the set-points are where the reels go, at
        their rate and acceleration (``core.plant.reels``).
        """
        thrust, lengths = self._combine(commands)
        if self.thrusters is not None:
            thrust = self.thrusters.apply(thrust, self.t)
        if self.reels is not None:
            lengths = self.reels.apply(lengths, self.rho_o[0])
        # Held over the interval; zero thrust adds exactly nothing, so it need not be looked at.
        self._held_thrust = None if thrust is None else thrust[None]
        self.applied_thrust = self._zero_thrust if thrust is None else thrust
        if lengths is not None:
            self.rho_o[0] = lengths

    def advance(self, stage_laws=None, reels_per_stage: bool = False, on_stage=None) -> FormationSnapshot:
        """Integrate one control interval.

        By default the applied commands are held over the interval (zero-order hold), as a
        controller in a separate node must see it. With ``stage_laws`` those laws are evaluated
        at every RK4 stage instead, on the stage's own state, as listing F.3 did inside its
        equations of motion (in-process only): each stage's thrust acts for that stage, and
        ``applied_thrust`` becomes the interval's RK4-weighted mean thrust (what it delivered).
        Their reel set-points are adopted at every stage only with ``reels_per_stage`` (the
        listing's variable-length tethers); otherwise the set-points applied before hold.
        ``on_stage(snapshot, thrust)`` is called at every stage, e.g. for the listing's counts.
        """
        s = self.setup
        if stage_laws is None:   # the whole interval in one kernel call, snapshot arrays included
            status, y, kin, slack = self._interval(self._held_thrust, s.dt, self.substeps, s.max_stretch_ratio)
        else:
            self.y = self._stage_interval(stage_laws, reels_per_stage, on_stage)
            status, y, kin, slack = self._interval(None, 0.0, 0, s.max_stretch_ratio)
        self.y = y
        self.step += 1
        self.t = step_time(self.step, s.control_dt)
        snap = self._snapshot_of(y, kin, slack)
        if status != HEALTHY:   # raises RunDiverged, naming the body or tether and the likely cause
            health.check(self.t, y[0], snap.tether_length, snap.unstretched_length, self._point_names,
                         self.tether_names, self.setup.max_stretch_ratio, self._likely_cause)
        return snap

    def _stage_interval(self, laws, reels_per_stage: bool, on_stage) -> np.ndarray:
        """The interval's substeps with the laws asked at every stage; the state after it."""
        if (half_spring := self._kernel_half_spring(laws, on_stage)) is not None:
            return self._kernel_stage_interval(half_spring, on_stage)
        h = self.setup.dt
        f, mean_thrust = self._stage_derivative(laws, reels_per_stage, on_stage)
        y = self.y
        for i in range(self.substeps):
            y = rk4_step(f, self.t + i * h, y, h)
        self.applied_thrust = mean_thrust
        self._held_thrust = None
        return y

    def _kernel_half_spring(self, laws, on_stage):
        """The one law when the kernel can ask it at every stage itself, else None.

        That is a single half-spring law (``kernel_half_spring``: its (F_t, Q_d)) on a point-mass
        formation with the kernel's RK4, where the thrust limit can never bite (no body has
        tethers enough to sum past it) and any stage observer is the listing's count of that law
        (``fidelity.SeedStageCount``: its ``delta_v``, ``dt`` and ``kernel_counts``). Everything
        else asks the laws from Python.
        """
        if len(laws) != 1 or not hasattr(laws[0], 'kernel_half_spring'):
            return None
        k = self.dynamics.kernel
        if k is None or isinstance(self.dynamics, LumpedTetherDynamics) or self.setup.integrator != 'rk4':
            return None
        if on_stage is not None and getattr(on_stage, 'kernel_counts', None) is None:
            return None
        thrust_n, _ = laws[0].kernel_half_spring
        most_tethers = np.bincount(self.setup.topology.pairs.ravel(), minlength=self.setup.masses.size).max()
        if not most_tethers * thrust_n * (1.0 + 1e-9) < self.setup.thrust_limit_n:
            return None
        return laws[0]

    def _kernel_stage_interval(self, law, on_stage) -> np.ndarray:
        """_stage_interval's substeps in one kernel call, the same operations in the same order."""
        thrust_n, deadband_m = law.kernel_half_spring
        y, mean = self.y.copy(), np.zeros_like(self.applied_thrust)
        counts = np.zeros(2)   # firing tethers, and the count's delta-V carried on from where it is
        if on_stage is not None:
            counts[1] = on_stage.delta_v
        count_dt = self.setup.dt if on_stage is None else on_stage.dt   # the count charges each stage its dt
        self.dynamics.kernel.rk4_half_spring(y, self.rho_o, self.setup.dt, self.substeps, float(deadband_m),
                                             float(thrust_n), mean, count_dt, counts)
        if on_stage is not None:
            on_stage.kernel_counts(int(counts[0]), float(counts[1]))
        self.applied_thrust = mean
        self._held_thrust = None
        return y

    def _likely_cause(self) -> str:
        d = self.dynamics
        return health.likely_cause(d.stiffness[0], d.masses[0], d.pairs, self._spring_names, self.setup.dt)

    def _stage_derivative(self, laws, reels_per_stage: bool, on_stage):
        """f(t, y) that asks the laws for commands at each call, and the array it averages
        their thrust into (RK4 weights, over all substeps of the interval)."""
        weights = itertools.cycle(RK4_WEIGHTS)
        mean_thrust = np.zeros_like(self.applied_thrust)
        per_substep = 1.0 / self.substeps

        def f(t, y):
            k = self.dynamics.tethers(y, self.rho_o)
            snap = self._snapshot_at(t, y, self.rho_o, k)
            thrust, lengths = self._combine([law.command(snap) for law in laws])
            if thrust is None:
                thrust = self._zero_thrust
            if on_stage is not None:
                on_stage(snap, thrust)
            dy = self.dynamics.derivative(y, self.rho_o, thrust[None] if thrust.any() else None, k)
            if reels_per_stage and lengths is not None:
                self.rho_o[0] = lengths   # after this stage's forces, as the listing updated rho_o
            mean_thrust[...] += (next(weights) * per_substep) * thrust
            return dy

        return f, mean_thrust

