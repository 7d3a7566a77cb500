"""Scenario dict (validated YAML, see docs/rigid_body.md) -> rigid-body simulation objects."""
from __future__ import annotations

import math

import numpy as np

from tether_sim.core.rigid.euler_angles import body_rates
from tether_sim.core.rigid.likins_pringle import precessing_euler_rates, spin_ratio
from tether_sim.core.rigid.orbit import EARTH_RADIUS_M, MU_EARTH_M3_S2, CircularOrbit
from tether_sim.core.rigid.rigid_body import RigidBody
from tether_sim.core.rigid.semi_rigid_body import SemiRigidBody
from tether_sim.core.rigid.simulation import (IntegratorSettings, RigidBodyParams, RigidBodySimulation,
                                              TorqueModel, simulate)
from tether_sim.core.rigid.timeseries import RigidBodyRun

MODELS = ('rigid_body', 'semi_rigid_body')


def orbit_from_config(orbit: dict) -> CircularOrbit:
    """{altitude_m}, {radius_m} or {radius_du} (1 DU = EARTH_RADIUS_M); optional nu0_deg, mu_m3_s2."""
    if 'altitude_m' in orbit:
        radius = EARTH_RADIUS_M + float(orbit['altitude_m'])
    elif 'radius_m' in orbit:
        radius = orbit['radius_m']
    else:
        radius = float(orbit['radius_du']) * EARTH_RADIUS_M
    return CircularOrbit(float(radius), float(orbit.get('mu_m3_s2', MU_EARTH_M3_S2)),
                         math.radians(float(orbit.get('nu0_deg', 0.0))))


def body_from_config(model: str, rb: dict) -> RigidBody | SemiRigidBody:
    if model == 'rigid_body':
        return RigidBody(float(rb['A_kg_m2']), float(rb['C_kg_m2']))
    if model == 'semi_rigid_body':
        r = rb['rotors']
        return SemiRigidBody(float(rb['A_kg_m2']), float(rb['C_kg_m2']), float(r['D']), float(r['J']), float(r['mu_d']))
    raise ValueError(f'model must be one of {MODELS}, not {model!r}')


def initial_state(body, orbit: CircularOrbit, rb: dict) -> np.ndarray:
    """Euler angles (phi0_deg, cone_angle_deg, psi0_deg) and their rates, mapped to body rates by eq 4.28.

    Rates: ``spin_ratio`` ('likins_pringle' for eq 4.41, or a number SR) precesses at orbit rate
    (4.38-4.39) with psi_dot = SR nu_dot; ``euler_rates_rad_s`` gives (phi_dot, theta_dot, psi_dot).
    """
    euler0 = np.radians([float(rb.get('phi0_deg', 0.0)), float(rb['cone_angle_deg']), float(rb.get('psi0_deg', 0.0))])
    if ('spin_ratio' in rb) == ('euler_rates_rad_s' in rb):
        raise ValueError('rigid_body needs exactly one of spin_ratio or euler_rates_rad_s')
    if 'spin_ratio' in rb:
        sr = rb['spin_ratio']
        sr = spin_ratio(euler0[1], body.C / body.A) if sr == 'likins_pringle' else float(sr)
        rates = precessing_euler_rates(orbit.mean_motion, sr)
    else:
        rates = np.asarray(rb['euler_rates_rad_s'], dtype=float)
    omega0 = body_rates(euler0, rates)
    if isinstance(body, SemiRigidBody):
        return body.initial_state(euler0, omega0, np.asarray(rb['rotors'].get('sigma0_rad_s', (0.0, 0.0, 0.0)), dtype=float))
    return body.initial_state(euler0, omega0)


def params_from_config(cfg: dict) -> RigidBodyParams:
    orbit = orbit_from_config(cfg['orbit'])
    body = body_from_config(cfg['model'], cfg['rigid_body'])
    pert = cfg.get('perturbations', {})
    integ = cfg.get('integrator', {})
    return RigidBodyParams(
        body=body, orbit=orbit, x0=initial_state(body, orbit, cfg['rigid_body']),
        torques=TorqueModel(bool(pert.get('gravity_gradient', True)),
                            bool(pert.get('required_precession_torque', False))),
        integrator=IntegratorSettings(integ.get('method', 'DOP853'), float(integ.get('rtol', 1e-10)),
                                      float(integ.get('atol', 1e-12)),
                                      float(integ['dt_s']) if 'dt_s' in integ else None))


def build_from_config(cfg: dict) -> RigidBodySimulation:
    return RigidBodySimulation(params_from_config(cfg))


def duration_from_config(cfg: dict, orbit: CircularOrbit) -> float:
    return float(cfg['duration_s']) if 'duration_s' in cfg else float(cfg['duration_orbits']) * orbit.period_s


def run_from_config(cfg: dict) -> tuple[RigidBodyRun, dict]:
    """The whole run of a scenario and its metrics; with ``metrics: {window_orbits: [k0, k1]}`` the
    sweeps over that window are added as b3_nod_deg_window and b3_shake_deg_window."""
    params = params_from_config(cfg)
    run = simulate(params, duration_from_config(cfg, params.orbit), float(cfg.get('output_dt_s', 10.0)))
    metrics = run.metrics()
    window = cfg.get('metrics', {}).get('window_orbits')
    if window is not None:
        w = run.metrics(tuple(window))
        metrics.update({'b3_nod_deg_window': w['b3_nod_deg'], 'b3_shake_deg_window': w['b3_shake_deg'],
                        'window_start_orbit': float(window[0]), 'window_end_orbit': float(window[1])})
    return run, metrics
