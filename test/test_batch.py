"""The batch integrator reproduces single runs and reduces tether lengths correctly."""
import numpy as np
import pytest

from tether_sim.core.batch import BatchSimulation, LengthStatistics, batch_key
from tether_sim.core.simulation import FormationSimulation
from tether_sim.scenario import load_scenario
from tether_sim.scenario.build import build_formation

# Scenarios of one topology that differ in everything a batch row may carry.
VARIANTS = [
    ['initial_conditions.spin_rate_ratio=-2.6', 'initial_conditions.cone_angle_deg=0'],
    ['initial_conditions.cone_angle_deg=140', 'tether.stiffness=2'],
    ['tether.damping_n_s_per_m=0.9', 'formation.mass_kg=150', 'initial_conditions.rho_m=10003'],
    ['orbit.radius_du=1.3', 'tether.unstretched_length_m=1000', 'initial_conditions.spin_rate_ratio=1.2'],
]
DURATION = 'duration=600'


def _setup(overrides):
    return build_formation(load_scenario('tethers_lp40', overrides + [DURATION]))


def _single(setup, startup_steps):
    sim = FormationSimulation(setup)
    stats = LengthStatistics(1, len(setup.unstretched_length), startup_steps)
    snap = sim.snapshot()
    stats.update(0, snap.tether_length[None], sim.rho_o)
    while not sim.done:
        snap = sim.advance()
        stats.update(sim.step, snap.tether_length[None], sim.rho_o)
    return sim.y[0], stats


def test_batch_equals_single_runs():
    setups = [_setup(v) for v in VARIANTS]
    batch = BatchSimulation(setups)
    stats = batch.run(startup_s=100.0)
    for b, setup in enumerate(setups):
        y, single = _single(setup, stats.startup_steps)
        np.testing.assert_allclose(batch.y[b], y, rtol=1e-12, atol=0.0)
        for name in ('minimum', 'maximum', 'total', 'slack_samples'):
            np.testing.assert_allclose(getattr(stats, name)[b], getattr(single, name)[0], rtol=1e-12)
        assert stats.ever_slack[b] == single.ever_slack[0]
        assert stats.max_relative_deviation()[b] == pytest.approx(single.max_relative_deviation()[0],
                                                                  rel=1e-9)


def test_batch_refuses_scenarios_of_different_kinds():
    a = _setup([])
    b = build_formation(load_scenario('tethers_lp40', ['duration=300']))
    assert batch_key(a) != batch_key(b)
    with pytest.raises(ValueError, match='same topology'):
        BatchSimulation([a, b])


def test_length_statistics_match_the_full_history():
    rng = np.random.default_rng(7)
    history = 10.0 + rng.normal(size=(50, 4, 3))
    rho_o = np.full((4, 3), 10.0)
    stats = LengthStatistics(4, 3, startup_steps=20)
    for step, length in enumerate(history):
        stats.update(step, length, rho_o)
    late = history[20:]
    mean = late.mean(axis=0)
    np.testing.assert_allclose(stats.mean, mean)
    np.testing.assert_allclose(stats.max_relative_deviation(), (np.abs(late - mean) / mean).max(axis=(0, 2)))
    np.testing.assert_allclose(stats.slack_fraction, (late < 10.0).mean(axis=0))
    np.testing.assert_array_equal(stats.ever_slack, (history < 10.0).any(axis=(0, 2)))
