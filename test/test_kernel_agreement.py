"""The compiled step kernel against the numpy reference (tether_sim/core/kernel.py, _kernel.c).

Every tether model and damper law, mixed models per tether, every topology, both J2 forms and
none, with thrust: 1,000 control intervals of two RK4 substeps each, the two must agree to
1e-12 relative (state, tether lengths and rates; tension relative to the spring's force scale
K rho_o, the scale its cancellation works at), for one scenario and for a batch. The kernel
repeats the reference's arithmetic operation by operation, so on this machine they agree to
the bit; the tolerance leaves room for another BLAS summing the reference differently.
"""
import dataclasses

import numpy as np
import pytest

from tether_sim.core import kernel
from tether_sim.core.formation import HEALTHY, NON_FINITE, OVERSTRETCHED, FormationDynamics
from tether_sim.core.simulation import FormationSimulation
from tether_sim.core.snapshot import Command
from tether_sim.core.tethers import TetherLaw
from tether_sim.scenario import load_scenario
from tether_sim.scenario.build import build_formation

pytestmark = pytest.mark.skipif(kernel.module() is None, reason='compiled kernel not built')

INTERVALS, SUBSTEPS, RTOL = 1000, 2, 1e-12
CUSTOM = ['formation.topology=custom',
          'formation.custom_bodies=[{name: a, mass_kg: 150, position: [0.6, 0, 0]}, '
          '{name: b, mass_kg: 250, position: [-0.4, 0.5, 0]}, {name: c, mass_kg: 200, position: [-0.3, -0.6, 0.1]}, '
          '{name: d, mass_kg: 90, position: [0, 0, 0.5]}]',
          'formation.custom_tethers=[{between: [a, b]}, {between: [b, c]}, {between: [c, a]}, '
          '{between: [d, a]}, {between: [d, b]}]']
TOPOLOGIES = {
    'two_body': ['formation.topology=two_body', 'formation.bodies=2'],
    'ring3': ['formation.topology=ring', 'formation.bodies=3'],
    'ring6': ['formation.topology=ring', 'formation.bodies=6'],
    'hub_and_spoke': ['formation.topology=hub_and_spoke', 'formation.bodies=5'],
    'closed_hub_and_spoke': ['formation.topology=closed_hub_and_spoke', 'formation.bodies=7'],
    'custom': CUSTOM,
}
J2 = {None: ['perturbations.j2=false'],
      'textbook': ['perturbations.j2=true', 'fidelity.j2_form=textbook'],
      'seed_eq_6_5': ['perturbations.j2=true', 'fidelity.j2_form=seed_eq_6_5']}


def setup_of(topology: str, model: str, damper: str, j2):
    return build_formation(load_scenario('tethers_lp40', TOPOLOGIES[topology] + J2[j2] + [
        f'tether.model={model}', f'fidelity.damper_law={damper}', 'tether.damping_n_s_per_m=0.5',
        'tether.stiffness=2' if model == 'quadratic' else 'tether.stiffness=20']))


def both(d: FormationDynamics, models=None):
    """The same dynamics on the numpy path and on the kernel (optionally other per-tether models)."""
    law = TetherLaw(models, d.law.damper_law) if models else d.law
    return [FormationDynamics(d.masses, d.pairs, law, d.stiffness, d.damping, d.j2_form, d.mu, backend=b)
            for b in ('numpy', 'compiled')]


def run(d: FormationDynamics, y0, rho_o, thrusts, dt):
    """INTERVALS control intervals; returns the series of states and tether kinematics."""
    y = y0.copy()
    states, kins = [], []
    for thrust in thrusts:
        kin = np.empty((4,) + rho_o.shape)
        status = d.rk4_interval(y, rho_o, thrust, dt, SUBSTEPS, y, kin)
        assert status == HEALTHY
        states.append(y.copy())
        kins.append(kin)
    return np.array(states), np.array(kins)


def thrust_series(rng, shape):
    """Piecewise-constant thrust, off a third of the time, up to 0.5 N per axis: it stirs up
    the formation enough that tension-only tethers go slack and taut again."""
    on = rng.random(INTERVALS) > 0.33
    return [rng.uniform(-0.5, 0.5, shape) if o else None for o in on]


def assert_agree(a, b, stiffness, rho_o, model_exponents):
    (ya, ka), (yb, kb) = a, b
    for q, (qa, qb) in {'position': (ya[:, :, 0], yb[:, :, 0]), 'velocity': (ya[:, :, 1], yb[:, :, 1]),
                        'length': (ka[:, 0], kb[:, 0]), 'rate': (ka[:, 1], kb[:, 1])}.items():
        err = np.abs(qa - qb).max() / np.abs(qa).max()
        assert err <= RTOL, f'{q}: relative difference {err:.3g}'
    force_scale = np.abs(stiffness * rho_o ** model_exponents).max()
    err = np.abs(ka[:, 2] - kb[:, 2]).max() / force_scale
    assert err <= RTOL, f'tension: difference {err:.3g} of K rho_o'


def compare(d, y0, rho_o, seed: int, dt: float, models=None):
    ref, fast = both(d, models)
    thrusts = thrust_series(np.random.default_rng(seed), y0.shape[:1] + y0.shape[2:])
    a, b = run(ref, y0, rho_o, thrusts, dt), run(fast, y0, rho_o, thrusts, dt)
    exponents = np.array([2.0 if m == 'quadratic' else 1.0 for m in ref.law.models])
    assert_agree(a, b, d.stiffness, rho_o, exponents)
    return a


CASES = ([('ring3', m, damper, 'textbook') for m in ('tension_only', 'full_spring', 'quadratic', 'none')
          for damper in ('equation', 'seed_code')]
         + [(t, 'tension_only', 'equation', 'seed_eq_6_5') for t in TOPOLOGIES]
         + [('hub_and_spoke', 'full_spring', 'seed_code', j2) for j2 in J2])


@pytest.mark.parametrize('topology, model, damper, j2', CASES)
def test_single_scenario_agrees(topology, model, damper, j2):
    s = setup_of(topology, model, damper, j2)
    a = compare(s.dynamics, s.initial_state[None], s.unstretched_length[None], seed=len(s.masses), dt=s.dt)
    if model == 'tension_only':   # the run went through slack and taut phases, thresholds included
        slack = a[1][:, 0] < a[1][:, 3]
        assert slack.any() and (~slack).any()


@pytest.mark.parametrize('topology', ['ring6', 'closed_hub_and_spoke', 'custom'])
def test_mixed_models_per_tether_agree(topology):
    s = setup_of(topology, 'tension_only', 'seed_code', 'textbook')
    models = tuple(('tension_only', 'full_spring', 'quadratic', 'none')[i % 4] for i in range(len(s.dynamics.pairs)))
    compare(s.dynamics, s.initial_state[None], s.unstretched_length[None], seed=3, dt=s.dt, models=models)


def test_batch_agrees_and_repeats_single_runs():
    """A batch of four different scenarios (stiffness, damping, masses, lengths) on both paths,
    and each row of the kernel's batch equal to the kernel run of that scenario alone."""
    setups = [setup_of('ring3', 'tension_only', 'equation', 'textbook') for _ in range(4)]
    rng = np.random.default_rng(7)
    masses = setups[0].dynamics.masses * rng.uniform(0.7, 1.3, (4, 3))
    stiffness, damping = rng.uniform(5, 40, (4, 3)), rng.uniform(0.01, 1.0, (4, 3))
    d0 = setups[0].dynamics
    law = TetherLaw(('tension_only', 'full_spring', 'quadratic'), 'seed_code')
    batch = FormationDynamics(masses, d0.pairs, law, stiffness, damping, d0.j2_form, d0.mu)
    y0 = np.stack([setups[0].initial_state] * 4)
    y0[:, 1] += rng.normal(0, 0.01, (4, 3, 3))
    rho_o = np.stack([setups[0].unstretched_length * f for f in (1.0, 0.9999, 1.0001, 0.99995)])
    a = compare(batch, y0, rho_o, seed=11, dt=setups[0].dt)
    thrusts = thrust_series(np.random.default_rng(11), (4, 3, 3))
    for b in (0, 3):
        single = FormationDynamics(masses[b:b + 1], d0.pairs, law, stiffness[b:b + 1], damping[b:b + 1],
                                   d0.j2_form, d0.mu, backend='compiled')
        ys, _ = run(single, y0[b:b + 1], rho_o[b:b + 1], [None if t is None else t[b:b + 1] for t in thrusts],
                    setups[0].dt)
        np.testing.assert_array_equal(ys[:, 0], a[0][:, b])


def test_derivative_and_tethers_agree_with_thrust_and_j2():
    s = setup_of('closed_hub_and_spoke', 'quadratic', 'seed_code', 'seed_eq_6_5')
    ref, fast = both(s.dynamics)
    y, rho = s.initial_state[None] * (1 + 1e-6), s.unstretched_length[None]
    thrust = np.random.default_rng(0).normal(size=(1, len(s.masses), 3))
    np.testing.assert_allclose(fast.derivative(y, rho, thrust), ref.derivative(y, rho, thrust), rtol=RTOL, atol=0)
    kr, kf = ref.tethers(y, rho), fast.tethers(y, rho)
    for f in ('vector', 'length', 'rate', 'tension'):
        np.testing.assert_allclose(getattr(kf, f), getattr(kr, f), rtol=RTOL, atol=1e-12)


@pytest.mark.parametrize('backend', ['numpy', 'compiled'])
def test_health_status_names_the_failure(backend):
    s = setup_of('ring3', 'tension_only', 'equation', None)
    d = both(s.dynamics)[('numpy', 'compiled').index(backend)]
    y, rho = s.initial_state[None].copy(), s.unstretched_length[None]
    out = np.empty_like(y)
    assert d.rk4_interval(y, rho, None, 1.0, 1, out) == HEALTHY
    assert d.rk4_interval(y, rho * 0.5, None, 1.0, 1, out, max_stretch=1.5) == OVERSTRETCHED
    y[0, 1, 2, 0] = np.nan
    assert d.rk4_interval(y, rho, None, 1.0, 1, out) == NON_FINITE


def test_simulation_runs_bit_for_bit_on_either_path():
    """FormationSimulation with the kernel gives the reference's states (and snapshots)."""
    s = setup_of('ring3', 'tension_only', 'equation', 'textbook')
    sims = []
    for backend in ('numpy', 'compiled'):
        d = s.dynamics
        dyn = FormationDynamics(d.masses, d.pairs, d.law, d.stiffness, d.damping, d.j2_form, d.mu, backend=backend)
        sims.append(FormationSimulation(dataclasses.replace(s, dynamics=dyn)))
    for k in range(300):
        snaps = []
        for sim in sims:
            sim.apply(None if k % 3 else {'c': Command(thrust=np.full((3, 3), 0.1 * np.sin(k)))})
            snaps.append(sim.advance())
        a, b = snaps
        for f in ('position', 'velocity', 'tether_length', 'tether_rate', 'tether_tension', 'tether_slack',
                  'unstretched_length'):
            np.testing.assert_allclose(getattr(b, f), getattr(a, f), rtol=RTOL, atol=0)


def test_without_the_extension_the_reference_runs_and_says_so():
    """An install whose extension did not build runs on numpy and says once how to build it."""
    import subprocess
    import sys
    code = ("import sys; sys.modules['tether_sim.core._kernel'] = None\n"
            "from tether_sim.scenario import load_scenario\n"
            "from tether_sim.scenario.build import build_formation\n"
            "from tether_sim.core.simulation import FormationSimulation\n"
            "sim = FormationSimulation(build_formation(load_scenario('tethers_lp40', ['duration=5'])))\n"
            "while not sim.done: sim.advance()\n"
            "print(sim.dynamics.kernel, sim.step)\n")
    r = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True, check=True)
    assert r.stdout.split() == ['None', '5']
    assert r.stderr.count('compiled step kernels are not built') == 1 and 'make setup' in r.stderr


class ConstantPush:
    """A perturbation the kernel has no term for: a uniform acceleration."""

    def __init__(self, a):
        self.a = np.asarray(a, float)

    def acceleration(self, r, v):
        return np.broadcast_to(self.a, r.shape)


def test_a_perturbation_without_kernel_term_runs_on_the_reference_path():
    s = setup_of('ring3', 'tension_only', 'equation', None)
    d = s.dynamics
    push = ConstantPush([1e-6, -2e-6, 3e-6])
    pert = FormationDynamics(d.masses, d.pairs, d.law, d.stiffness, d.damping, d.j2_form, d.mu, perturbations=[push])
    assert pert.kernel is None
    y, rho = s.initial_state[None], s.unstretched_length[None]
    np.testing.assert_allclose(pert.derivative(y, rho)[:, 1] - d.derivative(y, rho)[:, 1],
                               np.broadcast_to(push.a, (1, 3, 3)), rtol=1e-6, atol=1e-15)
    with pytest.raises(RuntimeError, match='ConstantPush'):
        FormationDynamics(d.masses, d.pairs, d.law, d.stiffness, d.damping, perturbations=[push],
                          backend='compiled').kernel


@pytest.mark.parametrize('topology', sorted(TOPOLOGIES))
def test_half_spring_law_in_the_kernel_is_its_numpy_reference_bit_for_bit(topology):
    """The compiled half-spring (eq 6.3) against the law's numpy code in a closed loop on every
    topology, its tethers starting slack so that pairs fire: the same thrust bits every step."""
    from tether_control.laws.half_spring import ThrusterHalfSpring
    start_short = ['initial_conditions.rho_m=9995', 'duration=300']   # slack at first: the pairs fire
    setup = build_formation(load_scenario('tethers_lp40', TOPOLOGIES[topology] + start_short))
    law, sim, fired = ThrusterHalfSpring(thrust_n=2.0, deadband_m=0.05), FormationSimulation(setup), 0
    snap = sim.snapshot()
    while not sim.done:
        compiled, reference = law.command(snap).thrust, law.reference(snap).thrust
        assert np.array_equal(compiled, reference), snap.step
        fired += law.firing(snap.tether_length, snap.unstretched_length).sum()
        sim.apply(Command(thrust=compiled))
        snap = sim.advance()
    assert fired > 0


class PythonStages:
    """A half-spring law without ``kernel_half_spring``: the simulation asks it from Python."""

    def __init__(self, law):
        self.law, self.thrust_n = law, law.thrust_n

    def command(self, snap):
        return self.law.command(snap)

    def firing(self, length, unstretched):
        return self.law.firing(length, unstretched)


@pytest.mark.parametrize('topology', sorted(TOPOLOGIES))
def test_half_spring_asked_at_every_stage_in_the_kernel_is_the_python_stage_path_bit_for_bit(topology):
    """Stage evaluation (listing F.3's thrusters inside the equations of motion) of one
    half-spring law, in one kernel call per interval against FormationSimulation's Python stage
    loop: the same states, applied (RK4-mean) thrust and seed counts, bit for bit, with two
    substeps an interval and the tethers slack at first so that pairs fire at some stages only."""
    from tether_control.laws.half_spring import ThrusterHalfSpring
    from tether_sim.fidelity import SeedStageCount
    overrides = ['initial_conditions.rho_m=9995', 'duration=300', 'integrator.dt_s=0.5', 'control.dt_s=1.0',
                 'formation.mass_kg=170', 'formation.hub_mass_kg=260']
    setup = build_formation(load_scenario('tethers_lp40', TOPOLOGIES[topology] + overrides))
    law = ThrusterHalfSpring(thrust_n=1.5, deadband_m=0.05)
    runs = []
    for laws in ([law], [PythonStages(law)]):
        sim, count = FormationSimulation(setup), SeedStageCount(laws, setup.dt)
        assert (sim._kernel_half_spring(laws, count) is not None) == (laws[0] is law)
        states, applied = [], []
        while not sim.done:
            sim.advance(stage_laws=laws, on_stage=count)
            states.append(sim.y.copy())
            applied.append(sim.applied_thrust.copy())
        runs.append((np.array(states), np.array(applied), count.num_firings, count.delta_v))
    (y_k, f_k, n_k, dv_k), (y_p, f_p, n_p, dv_p) = runs
    assert n_k > 0 and (n_k, dv_k) == (n_p, dv_p)
    assert np.array_equal(y_k, y_p) and np.array_equal(f_k, f_p)


def test_the_kernel_leaves_stage_evaluation_to_python_where_it_could_differ():
    """A thrust limit a body's tethers could sum past, two laws, or a stage observer other than
    the listing's count: the Python stage loop, which clamps, combines and calls as it says."""
    from tether_control.laws.half_spring import ThrusterHalfSpring
    from tether_sim.fidelity import SeedStageCount
    law = ThrusterHalfSpring(thrust_n=2.0)
    sim = FormationSimulation(build_formation(load_scenario('tethers_lp40', ['control.thrust_limit_n=3.9'])))
    assert sim._kernel_half_spring([law], None) is None   # two tethers a body: 4 N could pass 3.9 N
    sim = FormationSimulation(build_formation(load_scenario('tethers_lp40')))
    assert sim._kernel_half_spring([law], SeedStageCount([law], 1.0)) is law
    assert sim._kernel_half_spring([law, law], None) is None
    assert sim._kernel_half_spring([law], lambda snap, thrust: None) is None


@pytest.mark.parametrize('topology', sorted(TOPOLOGIES))
def test_sampled_half_spring_in_the_kernel_is_its_numpy_reference_bit_for_bit(topology):
    """The pulse-modulation half-spring (half_spring_pwm.py) against its numpy code in a closed
    loop on every topology, unequal masses, tethers slack at first: the same thrust bits every
    step, pairs firing with forces below F_t (the stopping force) and at it."""
    from tether_control.laws.half_spring_pwm import ThrusterHalfSpringPwm
    overrides = ['initial_conditions.rho_m=9990', 'duration=400', 'formation.mass_kg=170', 'formation.hub_mass_kg=260']
    setup = build_formation(load_scenario('tethers_lp40', TOPOLOGIES[topology] + overrides))
    law, sim = ThrusterHalfSpringPwm(setup.control_dt, thrust_n=1.5, deadband_m=0.05, recovery_s=7.0), FormationSimulation(setup)
    forces = []
    snap = sim.snapshot()
    while not sim.done:
        compiled, reference = law.command(snap).thrust, law.reference(snap).thrust
        assert np.array_equal(compiled, reference), snap.step
        forces.append(law.pair_force(snap))
        sim.apply(Command(thrust=compiled))
        snap = sim.advance()
    forces = np.concatenate(forces)
    assert (forces == 1.5).any() and ((forces > 0.0) & (forces < 1.5)).any()


def test_half_spring_kernel_refuses_arrays_it_cannot_read():
    k, pos, pairs = kernel.module(), np.zeros((3, 3)), np.array([[0, 1], [1, 2]], np.int64)
    with pytest.raises(ValueError, match='pairs: a body index out of range'):
        k.half_spring(pos, np.array([[0, 3]], np.int64), np.ones(1), np.ones(1), 0.1, 2.0, np.empty((3, 3)))
    with pytest.raises(ValueError, match='rho_o'):
        k.half_spring(pos, pairs, np.ones(2), np.ones(3), 0.1, 2.0, np.empty((3, 3)))
    with pytest.raises(ValueError, match='out'):
        k.half_spring(pos, pairs, np.ones(2), np.ones(2), 0.1, 2.0, np.empty((2, 3)))
    with pytest.raises(ValueError, match='half_spring_pwm: pairs: a body index out of range'):
        k.half_spring_pwm(pos, np.array([[0, 3]], np.int64), np.ones(3), np.ones(1), np.ones(1), np.ones(1),
                          0.1, 2.0, 0.1, 10.0, np.empty((3, 3)))
    with pytest.raises(ValueError, match='rate'):
        k.half_spring_pwm(pos, pairs, np.ones(3), np.ones(2), np.ones(3), np.ones(2), 0.1, 2.0, 0.1, 10.0,
                          np.empty((3, 3)))


@pytest.mark.parametrize('preset', ['thrusters_only_circular', 'thrusters_only_projected_circular'])
@pytest.mark.parametrize('speed_up', [1.0, 1.04])   # 1.04: every orbit eccentric, e ~ 0.08
def test_reference_orbit_of_one_instant_in_the_kernel_agrees_with_its_numpy_code(preset, speed_up):
    """kepler and hill_state of one instant (the formation-keeping law asks them at every
    command) against their numpy code, at 1,001 times over a month: positions to 1e-12 of the
    orbit radius, velocities to 1e-12 of the orbit speed, the frame to 1e-14."""
    from tether_sim.core import relative_orbit as ro
    setup = build_formation(load_scenario(preset))
    r0, v0, m = setup.initial_state[0], setup.initial_state[1] * speed_up, setup.masses
    scale_r, scale_v = np.linalg.norm(r0, axis=1).max(), np.linalg.norm(v0, axis=1).max()
    for t in np.linspace(-3.0e4, 2.6e6, 1001):
        r, v = ro.kepler(r0, v0, t)
        r_ref, v_ref = ro.kepler_reference(r0, v0, t)
        assert np.abs(r - r_ref).max() <= 1e-12 * scale_r and np.abs(v - v_ref).max() <= 1e-12 * scale_v
        compiled, reference = ro.hill_state(r, v, m), ro.hill_state_reference(r, v, m)
        assert np.abs(compiled[0] - reference[0]).max() <= 1e-12 * scale_r
        assert np.abs(compiled[1] - reference[1]).max() <= 1e-12 * scale_v
        assert np.abs(compiled[2] - reference[2]).max() <= 1e-14


def test_kepler_in_the_kernel_refuses_an_unbound_orbit_as_the_numpy_code_does():
    from tether_sim.core import relative_orbit as ro
    r0, v0 = np.array([[7.0e6, 0.0, 0.0]]), np.array([[0.0, 11.0e3, 0.0]])   # past escape speed
    for kepler in (ro.kepler, ro.kepler_reference):
        with pytest.raises(ValueError, match='not on a bound orbit'):
            kepler(r0, v0, 10.0)
