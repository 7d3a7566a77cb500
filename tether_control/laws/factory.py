"""The control laws a scenario names, built from its controller entries."""
from tether_sim.scenario import Scenario

from .constant_tension import ConstantTension
from .half_spring import ThrusterHalfSpring
from .programmed_reels import ProgrammedReels


def build_law(entry: dict, scenario: Scenario):
    """One law object from a validated `control.controllers` entry."""
    law = entry['law']
    if law == 'thruster_half_spring':
        return ThrusterHalfSpring(entry['thrust_n'], entry['deadband_m'])
    if law == 'constant_tension':
        return ConstantTension(scenario['control']['dt_s'], entry['tension_threshold_n'],
                               entry['reel_in_rate_m_s'], entry['reel_out_rate_m_s'])
    if law == 'precession_torque':
        hold = scenario['control']['dt_s'] if entry['hold_averaged'] else 0.0
        if scenario['model'] == 'formation':
            from .precession_formation import FormationPrecessionTorque
            return FormationPrecessionTorque(hold_s=hold)
        from tether_sim.core.rigid.config import params_from_config

        from .precession_torque import PrecessionTorqueLaw
        p = params_from_config(scenario.data)
        return PrecessionTorqueLaw(p.body.A, p.body.C, p.orbit, hold_s=hold)
    if law == 'programmed_reels':
        from tether_sim.profiles import reel_profile
        t, lengths = reel_profile(scenario, entry)
        return ProgrammedReels(t, lengths, entry['deadband_m'])
    raise ValueError(f'control law {law!r} has no formation implementation')


def build_laws(scenario: Scenario) -> list:
    return [build_law(e, scenario) for e in scenario['control']['controllers']]
