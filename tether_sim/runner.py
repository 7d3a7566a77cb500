"""Offline, in-process runs: the scenario's laws close the loop around the core, no ROS.

The loop is the one the simulator node runs in lockstep: snapshot -> laws -> commands held
for one control interval -> next snapshot, so both give the same states.
"""
import sys
import time
from dataclasses import dataclass

import numpy as np

from tether_control.laws.factory import build_laws
from tether_control.laws.precession_torque import DeltaVLedger

from .core import metrics as formation_metrics
from .core.command_guard import CommandGuard
from .core.health import RunDiverged
from .core.rigid import RigidBodyRun, build_from_config, run_from_config
from .core.series import FormationSeries
from .core.simulation import FormationSetup, FormationSimulation
from .fidelity import Fidelity, SeedStageCount, build_fidelity_laws
from .scenario import Scenario
from .scenario.build import build_formation


@dataclass
class RunResult:
    scenario: Scenario
    setup: FormationSetup | None     # formation runs only
    series: FormationSeries | RigidBodyRun
    metrics: dict
    wall_s: float
    diverged: RunDiverged | None = None   # set when the run stopped early; results go up to then
    rejected_commands: dict | None = None  # command-guard counts per kind

    @property
    def steps(self) -> int:
        return len(self.series.t) - 1


class Progress:
    """A one-line progress report on stderr, at most every `every_s` seconds of wall time."""

    def __init__(self, total: int, label: str, enabled: bool = True, every_s: float = 1.0):
        self.total, self.label, self.enabled, self.every_s = total, label, enabled, every_s
        self.start = self.last = time.monotonic()

    def update(self, done: int) -> None:
        now = time.monotonic()
        if not self.enabled or now - self.last < self.every_s:
            return
        self.last = now
        rate = done / max(now - self.start, 1e-9)
        eta = (self.total - done) / rate if rate > 0 else float('inf')
        sys.stderr.write(f'\r{self.label}: {100.0 * done / self.total:5.1f}% '
                         f'({done}/{self.total} steps, {rate:,.0f} steps/s, ~{eta:,.0f} s left) ')
        sys.stderr.flush()

    def finish(self) -> None:
        if self.enabled and self.last != self.start:
            sys.stderr.write('\n')


def _warn(kind: str, text: str) -> None:
    sys.stderr.write(f'warning: {text} [{kind}; counted from now on]\n')


def run_formation(scenario: Scenario, progress: bool = False) -> RunResult:
    setup = build_formation(scenario)
    fid = Fidelity.of(scenario)
    sim = FormationSimulation(setup, CommandGuard(report=_warn))
    laws = build_fidelity_laws(scenario, fid)
    stage_laws = laws if fid.stage_evaluated else None
    # Reels set per stage must not also move at the sampled instant.
    sampled = not (fid.stage_evaluated and fid.reels_per_stage)
    seed = SeedStageCount(laws, setup.dt) if fid.delta_v_accounting == 'seed_stage_count' else None
    snap = sim.snapshot()
    series = FormationSeries.for_snapshot(snap, capacity=setup.n_steps + 1)
    bar = Progress(setup.n_steps, scenario.name, progress)
    t0 = time.perf_counter()
    diverged = None
    try:
        while not sim.done:
            if sampled:
                sim.apply([law.command(snap) for law in laws])
            row = series.size
            series.append(snap, sim.applied_thrust)
            snap = sim.advance(stage_laws, fid.reels_per_stage, seed)
            if stage_laws is not None:
                series.set_thrust(row, sim.applied_thrust)
            bar.update(sim.step)
        series.append(snap)
    except RunDiverged as e:
        diverged = e
    bar.finish()
    wall = time.perf_counter() - t0
    m = formation_metrics.compute(series, setup.cone_angle, setup.nu_dot, setup.control_dt)
    if seed is not None:
        m['delta_v_total_m_s'], m['thruster_firings'] = seed.delta_v, seed.num_firings
    return RunResult(scenario, setup, series, m, wall, diverged, dict(sim.guard.counts))


def delta_v_ledgers(scenario: Scenario) -> list[DeltaVLedger]:
    """One ledger per precession-torque law: the rigid-body delta-V (eq 6.16) of its torques."""
    return [DeltaVLedger(e['disk_radius_m'], e['disk_mass_kg'])
            for e in scenario['control']['controllers'] if e['law'] == 'precession_torque']


def run_rigid(scenario: Scenario, progress: bool = False) -> RunResult:
    """Rigid/semi-rigid body: one adaptive run, or the control loop when laws are named."""
    t0 = time.perf_counter()
    laws = build_laws(scenario)
    if not laws:
        run, metrics = run_from_config(scenario.data)
        return RunResult(scenario, None, run, metrics, time.perf_counter() - t0)
    sim = build_from_config(scenario.data)
    ledgers = delta_v_ledgers(scenario)
    ts, xs = [sim.t], [sim.x]
    snap = sim.snapshot()
    bar = Progress(sim.n_steps, scenario.name, progress)
    while not sim.done:
        commands = [law.command(snap) for law in laws]
        for ledger, c in zip(ledgers, commands):
            ledger.add(c, sim.control_dt)
        sim.apply(commands)
        snap = sim.advance()
        ts.append(sim.t)
        xs.append(sim.x)
        bar.update(sim.step)
    bar.finish()
    run = RigidBodyRun.from_states(sim.params, np.array(ts), np.array(xs))
    metrics = run.metrics() | {'delta_v_total_m_s': sum(ledger.total_m_s for ledger in ledgers)}
    return RunResult(scenario, None, run, metrics, time.perf_counter() - t0)


def run(scenario: Scenario, progress: bool = False) -> RunResult:
    """Run any scenario in-process."""
    if scenario['model'] == 'formation':
        return run_formation(scenario, progress)
    return run_rigid(scenario, progress)
