"""The run summary (docs/metrics.md vocabulary) of a run rebuilt from messages.

The monitor node (live) and `tether analyze` (from MCAP) both end here, and compute exactly what
`tether run` computes in-process: the same metric functions on the same series.
"""
import numpy as np

from tether_control.laws.precession_torque import DeltaVLedger
from tether_msgs_py.run_series import RunSeries
from tether_sim.core import metrics as formation_metrics
from tether_sim.core.rigid import RigidBodyRun, params_from_config
from tether_sim.core.snapshot import Command
from tether_sim.scenario import load_scenario
from tether_sim.scenario.build import build_formation


class RunSummary:
    """Built once per run (the scenario and its set-up), called whenever a summary is wanted."""

    def __init__(self, scenario_data: dict):
        self.scenario = load_scenario(scenario_data)
        if self.scenario['model'] == 'formation':
            self.setup = build_formation(self.scenario)
        else:
            self.params = params_from_config(self.scenario.data)

    def __call__(self, run: RunSeries) -> dict:
        """{"scenario", "model", "duration_s", "steps", "metrics"} as `tether run --json` prints it."""
        s = self.scenario
        if s['model'] == 'formation':
            series = run.series
            metrics = formation_metrics.compute(series, self.setup.cone_angle, self.setup.nu_dot,
                                                self.setup.control_dt)
            t = series.t
        else:
            t, states, torque = run.rigid_states()
            metrics = RigidBodyRun.from_states(self.params, t, states).metrics()
            entries = [e for e in s['control']['controllers'] if e['law'] == 'precession_torque']
            if entries:
                ledger = DeltaVLedger(entries[0]['disk_radius_m'], entries[0]['disk_mass_kg'])
                for row in torque[:-1]:
                    ledger.add(Command(torque=row), s['control']['dt_s'])
                metrics['delta_v_total_m_s'] = ledger.total_m_s
        return {'scenario': s.name, 'model': s['model'], 'duration_s': float(np.asarray(t)[-1]),
                'steps': len(t) - 1, 'metrics': metrics}
