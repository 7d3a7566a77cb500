"""Metrics of a recorded run: ``RunMetrics``, the monitor's own, on the run rebuilt from the file."""
from __future__ import annotations

from dataclasses import dataclass

from tether_sim.core.rigid import RigidBodyRun
from tether_sim.core.series import FormationSeries
from tether_sim.core.simulation import FormationSetup
from tether_msgs_py.lockstep import FINISHED
from tether_sim.outputs import run_summary

from .run_summary import RunMetrics

from .recording_series import RecordedRun


@dataclass(frozen=True)
class RecordedAnalysis:
    run: RecordedRun
    series: FormationSeries | RigidBodyRun
    metrics: dict
    setup: FormationSetup | None = None   # formation runs: cone angle, control interval, ...

    @property
    def unfinished(self) -> bool:
        """The file holds a run that stopped early (the simulator failed, was killed or
        interrupted); a recording without any status (e.g. made by other tools) is not judged."""
        return self.run.status.run_state not in (None, FINISHED)

    @property
    def partial(self) -> bool:
        return not self.run.status.complete or self.unfinished

    def notes(self) -> list[str]:
        """What a reader of the result must know: partial file, lost steps, missing thrust."""
        status, t = self.run.status, float(self.series.t[-1])
        out = []
        if not status.complete:
            out.append(f'partial result: the file was cut short ({status.cut_short}); '
                       f'the run up to t = {t:g} s ({status.states - 1} steps) was recovered')
        if self.unfinished:
            why = f': {status.run_message}' if status.run_message not in (None, '', status.run_state) else ''
            out.append(f'partial result: the run did not finish (the simulator\'s last status was '
                       f'{status.run_state!r}{why}); the run up to t = {t:g} s ({status.states - 1} steps) '
                       f'was recovered')
        if status.states_dropped:
            out.append(f'{status.states_dropped} states lack some state message and are left out')
        if status.thrust_missing:
            out.append(f'{status.thrust_missing} steps have no applied thrust or torque recorded; '
                       'their thrust counts as zero in delta-V and firings')
        return out

    def summary(self) -> dict:
        """`tether run --json`'s shape, plus how much of the run the file held."""
        return run_summary(self.run.scenario, self.series, self.metrics) | {
            'recording': {'file': self.run.path, **self.run.status.as_dict()}}


def analyze(run: RecordedRun) -> RecordedAnalysis:
    metrics = RunMetrics(run.scenario)
    series, values = metrics(run.run)
    return RecordedAnalysis(run, series, values, metrics.setup if metrics.formation else None)
