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
    if orbit['altitude_m'] is not None:
        radius = EARTH_RADIUS_M + orbit['altitude_m']
    elif orbit['radius_m'] is not None:
        radius = orbit['radius_m']
    else:
        radius = orbit['radius_du'] * EARTH_RADIUS_M
    return CircularOrbit(float(radius), orbit['mu_m3_s2'], math.radians(orbit['nu0_deg']))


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
    euler0 = np.radians([rb['phi0_deg'], rb['cone_angle_deg'], rb['psi0_deg']])
    if rb['spin_ratio'] is not None:
        sr = rb['spin_ratio']
        sr = spin_ratio(euler0[1], body.C / body.A) if sr == 'likins_pringle' else float(sr)
        rates = precessing_euler_rates(orbit.mean_motion, sr)
    else:
        rates = np.asarray(rb['euler_rates_rad_s'], dtype=float)
    omega0 = body_rates(euler0, rates)
    if isinstance(body, SemiRigidBody):
        return body.initial_state(euler0, omega0, np.asarray(rb['rotors']['sigma0_rad_s'], dtype=float))
    return body.initial_state(euler0, omega0)


def params_from_config(cfg: dict) -> RigidBodyParams:
    orbit = orbit_from_config(cfg['orbit'])
    body = body_from_config(cfg['model'], cfg['rigid_body'])
    pert, integ = cfg['perturbations'], cfg['integrator']
    return RigidBodyParams(
        body=body, orbit=orbit, x0=initial_state(body, orbit, cfg['rigid_body']),
        torques=TorqueModel(pert['gravity_gradient'], pert['required_precession_torque']),
        integrator=IntegratorSettings(integ['method'], integ['rtol'], integ['atol'], integ['dt_s']))


def build_from_config(cfg: dict) -> RigidBodySimulation:
    params = params_from_config(cfg)
    dt = cfg['control']['dt_s']
    return RigidBodySimulation(params, dt, int(round(duration_from_config(cfg, params.orbit) / dt)))


def duration_from_config(cfg: dict, orbit: CircularOrbit) -> float:
    return cfg['duration'] if cfg['duration'] is not None else cfg['duration_orbits'] * orbit.period_s


def run_from_config(cfg: dict) -> tuple[RigidBodyRun, dict]:
    """The whole run of a scenario and its metrics; with ``metrics: {window_orbits: [k0, k1]}`` the
    sweeps over that window are added as b3_nod_deg_window and b3_shake_deg_window."""
    params = params_from_config(cfg)
    run = simulate(params, duration_from_config(cfg, params.orbit), cfg['output_dt_s'])
    metrics = run.metrics()
    window = cfg['metrics']['window_orbits']
    if window is not None:
        w = run.metrics(tuple(window))
        metrics.update({'b3_nod_deg_window': w['b3_nod_deg'], 'b3_shake_deg_window': w['b3_shake_deg'],
                        'window_start_orbit': float(window[0]), 'window_end_orbit': float(window[1])})
    return run, metrics
