"""Metrics of a run rebuilt from messages, live (monitor node) or from a file (`tether analyze`).

Both compute exactly what `tether run` computes in-process: ``core.metrics.compute`` on the same
formation series with the scenario's cone angle, orbit rate and control interval; for a rigid
body ``RigidBodyRun.from_states(...).metrics()`` plus the eq 6.16 delta-V of the applied torques,
booked as ``run_rigid`` books it.
"""
import numpy as np

from tether_msgs_py.run_series import RunSeries
from tether_sim.core import metrics as formation_metrics
from tether_sim.core.rigid import RigidBodyRun, params_from_config
from tether_sim.core.snapshot import Command
from tether_sim.outputs import run_summary
from tether_sim.runner import delta_v_ledgers
from tether_sim.scenario import Scenario
from tether_sim.scenario.build import build_formation


class RunMetrics:
    """Built once per run (the scenario's set-up), called whenever metrics are wanted."""

    def __init__(self, scenario: Scenario):
        self.scenario = scenario
        self.formation = scenario['model'] == 'formation'
        if self.formation:
            self.setup = build_formation(scenario)
        else:
            self.params = params_from_config(scenario.data)

    def __call__(self, run: RunSeries) -> tuple:
        """(series, metrics): the FormationSeries or RigidBodyRun and its metric dict."""
        if self.formation:
            s = self.setup
            return run.series, formation_metrics.compute(run.series, s.cone_angle, s.nu_dot, s.control_dt)
        t, states, torque = run.rigid_states()
        body_run = RigidBodyRun.from_states(self.params, t, states)
        metrics = body_run.metrics()
        ledgers = delta_v_ledgers(self.scenario)
        if ledgers:
            dt = self.scenario['control']['dt_s']
            for row in torque[:-1]:   # the last state is not followed by an interval
                for ledger in ledgers:
                    ledger.add(Command(torque=row), dt)
            metrics['delta_v_total_m_s'] = sum(ledger.total_m_s for ledger in ledgers)
        return body_run, metrics

    def summary(self, run: RunSeries) -> dict:
        """{"scenario", "model", "duration_s", "steps", "metrics"} as `tether run --json` prints it."""
        series, metrics = self(run)
        return run_summary(self.scenario, series, metrics)
