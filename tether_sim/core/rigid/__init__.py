"""Rigid and semi-rigid axisymmetric body in a circular orbit (chapter IV, appendix A, section 6.3).

Modules, one job each: ``euler_angles`` (3-1-3 kinematics, 4.5-4.36), ``orbit`` (the circular
orbit, 4.29), ``gravity_gradient`` (4.30-4.31), ``rigid_body`` (4.20-4.23), ``semi_rigid_body``
(4.51, 4.60-4.69), ``likins_pringle`` (4.38-4.41), ``precession`` (6.6-6.14), ``sweeps``
(listing F.1), ``integration`` (solve_ivp and RK4 with its stability check), ``simulation``,
``timeseries`` and ``config`` (scenario dict -> objects).
"""
from tether_sim.core.rigid.config import build_from_config, params_from_config, run_from_config
from tether_sim.core.rigid.integration import StepOutsideStabilityRegion
from tether_sim.core.rigid.orbit import CircularOrbit
from tether_sim.core.rigid.rigid_body import RigidBody
from tether_sim.core.rigid.semi_rigid_body import SemiRigidBody
from tether_sim.core.rigid.simulation import (IntegratorSettings, RigidBodyParams, RigidBodySimulation,
                                              TorqueModel, simulate)
from tether_sim.core.rigid.timeseries import RigidBodyRun

__all__ = ['CircularOrbit', 'IntegratorSettings', 'RigidBody', 'RigidBodyParams', 'RigidBodyRun',
           'RigidBodySimulation', 'SemiRigidBody', 'StepOutsideStabilityRegion', 'TorqueModel',
           'build_from_config', 'params_from_config', 'run_from_config', 'simulate']
