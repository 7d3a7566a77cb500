"""Tether-length profiles for programmed reels (section 6.2.2), from free flight or a file."""
import numpy as np

from .core.simulation import FormationSimulation
from .scenario import Scenario, load_scenario
from .scenario.build import build_formation


def free_flight_lengths(scenario: Scenario) -> tuple[np.ndarray, np.ndarray]:
    """Tether lengths over time of the same set-up flown with no tethers, no J2, no control."""
    free = load_scenario(scenario.data | {'name': scenario.name}, overrides=[
        'tether.model=none', 'perturbations.j2=false', 'control.controllers=[]'])
    sim = FormationSimulation(build_formation(free))
    t, lengths = [0.0], [sim.snapshot().tether_length]
    while not sim.done:
        snap = sim.advance()
        t.append(snap.t)
        lengths.append(snap.tether_length)
    return np.array(t), np.array(lengths)


def reel_profile(scenario: Scenario, entry: dict) -> tuple[np.ndarray, np.ndarray]:
    if entry['profile'] == 'free_flight':
        return free_flight_lengths(scenario)
    from .analysis.recording_series import series_from_mcap
    series = series_from_mcap(entry['recording'])
    return series.t, series.tether_length
