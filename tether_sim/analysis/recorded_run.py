"""Metrics of a recorded run, by the functions the runner and the monitor use on the same series.

Formation: ``core.metrics.compute`` with the cone angle, orbit rate and control interval of the
recorded scenario (``build_formation``), exactly as ``run_formation`` calls it. Rigid body:
``RigidBodyRun.from_states(...).metrics()``, plus the delta-V of the recorded torque commands
for precession-torque laws, as ``run_rigid`` books it.
"""
from __future__ import annotations

from dataclasses import dataclass

from tether_sim.core import metrics as formation_metrics
from tether_sim.core.rigid import RigidBodyRun, params_from_config
from tether_sim.core.series import FormationSeries
from tether_sim.core.simulation import FormationSetup
from tether_sim.core.snapshot import Command
from tether_sim.outputs import run_summary
from tether_sim.runner import delta_v_ledgers
from tether_sim.scenario.build import build_formation

from .recording_series import RecordedRun


@dataclass(frozen=True)
class RecordedAnalysis:
    run: RecordedRun
    series: FormationSeries | RigidBodyRun
    metrics: dict
    setup: FormationSetup | None = None   # formation runs: cone angle, control interval, ...

    @property
    def partial(self) -> bool:
        return not self.run.status.complete

    def notes(self) -> list[str]:
        """What a reader of the result must know: partial file, lost steps, missing thrust."""
        status, t = self.run.status, float(self.series.t[-1])
        out = []
        if not status.complete:
            out.append(f'partial result: the file was cut short ({status.cut_short}); '
                       f'the run up to t = {t:g} s ({status.states - 1} steps) was recovered')
        if status.states_dropped:
            out.append(f'{status.states_dropped} states lack some state message and are left out')
        if status.thrust_missing:
            out.append(f'{status.thrust_missing} steps have no thrust_applied message; '
                       'their thrust counts as zero in delta-V and firings')
        return out

    def summary(self) -> dict:
        """`tether run --json`'s shape, plus how much of the run the file held."""
        return run_summary(self.run.scenario, self.series, self.metrics) | {
            'recording': {'file': self.run.path, **self.run.status.as_dict()}}


def _rigid_metrics(run: RecordedRun) -> tuple[RigidBodyRun, dict]:
    rigid, scenario = run.rigid, run.scenario
    body_run = RigidBodyRun.from_states(params_from_config(scenario.data), rigid.t, rigid.states)
    metrics = body_run.metrics()
    ledgers = delta_v_ledgers(scenario)
    if ledgers:
        dt = scenario['control']['dt_s']
        for torque in rigid.torque[:-1]:   # the last state is not followed by an interval
            for ledger in ledgers:
                ledger.add(Command(torque=torque), dt)
        metrics['delta_v_total_m_s'] = sum(ledger.total_m_s for ledger in ledgers)
    return body_run, metrics


def analyze(run: RecordedRun) -> RecordedAnalysis:
    if run.series is None:
        return RecordedAnalysis(run, *_rigid_metrics(run))
    setup = build_formation(run.scenario)
    metrics = formation_metrics.compute(run.series, setup.cone_angle, setup.nu_dot, setup.control_dt)
    return RecordedAnalysis(run, run.series, metrics, setup)
