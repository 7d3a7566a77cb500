"""Offline, in-process runs: the scenario's laws close the loop around the core, no ROS.

The loop is the one the simulator node runs in lockstep: snapshot -> laws -> commands held
for one control interval -> next snapshot, so both give the same states. A scenario whose
fidelity asks for ``integrator_stages`` has its laws evaluated at every RK4 stage instead, as
listing F.3 did (docs/fidelity.md); only an in-process run can do that.
"""
import sys
import time
from dataclasses import dataclass

from .core import metrics as formation_metrics
from .core.series import FormationSeries
from .core.simulation import FormationSetup, FormationSimulation
from .fidelity import Fidelity, SeedStageCount, build_fidelity_laws
from .scenario import Scenario
from .scenario.build import build_formation


@dataclass
class RunResult:
    scenario: Scenario
    setup: FormationSetup
    series: FormationSeries
    metrics: dict
    wall_s: float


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


def run_formation(scenario: Scenario, progress: bool = False) -> RunResult:
    setup = build_formation(scenario)
    fid = Fidelity.of(scenario)
    sim = FormationSimulation(setup)
    laws = build_fidelity_laws(scenario, fid)
    stage_laws = laws if fid.stage_evaluated else None
    # Reels set per stage must not also move at the sampled instant.
    sampled = not (fid.stage_evaluated and fid.reels_per_stage)
    seed = SeedStageCount(laws, setup.dt) if fid.delta_v_accounting == 'seed_stage_count' else None
    snap = sim.snapshot()
    series = FormationSeries.for_snapshot(snap, capacity=setup.n_steps + 1)
    bar = Progress(setup.n_steps, scenario.name, progress)
    t0 = time.perf_counter()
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
    bar.finish()
    wall = time.perf_counter() - t0
    m = formation_metrics.compute(series, setup.cone_angle, setup.nu_dot, setup.control_dt)
    if seed is not None:
        m['delta_v_total_m_s'], m['thruster_firings'] = seed.delta_v, seed.num_firings
    return RunResult(scenario, setup, series, m, wall)
