"""The figures of a recorded run, as PNG bytes: the plot modules' own figures, nothing redrawn."""
from __future__ import annotations

import tempfile
from pathlib import Path

from tether_sim.analysis.recorded_run import RecordedAnalysis
from tether_sim.plots.formation import actuator_figures, formation_figures
from tether_sim.plots.rigid_body import plot_rigid_body_run

CAPTIONS = {
    'tether_length': 'Tether lengths over time',
    'distance_from_com': 'Distance of each body from the system CoM',
    'positions_orbit_frame': 'Body paths relative to the CoM, orbit frame',
    'positions_strobo_frame': 'Body paths relative to the CoM, stroboscopic frame',
    'delta_v_firings': 'Delta-V and thruster firings over time (applied thrust)',
    'reel_length': 'Reel (unstretched) tether lengths',
}


def _caption(path: Path, name: str) -> str:
    stem = path.stem.removeprefix(f'{name}_')
    return CAPTIONS.get(stem, stem.replace('_', ' ').capitalize())


def figures(analysis: RecordedAnalysis) -> list[tuple[str, bytes]]:
    """(caption, PNG) of every standard figure of the run, in the plot modules' order."""
    name = analysis.run.scenario.name
    max_points = analysis.run.scenario['output']['plot_max_points']
    with tempfile.TemporaryDirectory(prefix='tether_report_') as tmp:
        if analysis.setup is None:
            paths = plot_rigid_body_run(analysis.series, tmp, name)
        else:
            setup = analysis.setup
            paths = (formation_figures(analysis.series, setup.cone_angle, tmp, name, max_points)
                     + actuator_figures(analysis.series, setup.control_dt, tmp, name, max_points))
        return [(_caption(Path(p), name), Path(p).read_bytes()) for p in paths]
