"""Malformed scenarios are rejected with messages naming field, value and what is allowed."""
import pytest

from tether_sim.scenario import ScenarioError, list_presets, load_scenario

CASES = [
    (['tether.colour=red'], 'tether.colour', 'unknown key'),
    (['duration=abc'], 'duration', 'wrong type'),
    (['formation.mass_kg=-200'], 'formation.mass_kg', '> 0'),
    (['tether.unstretched_length_m=0'], 'tether.unstretched_length_m', '> 0'),
    (['tether.unstretched_length_m=-5'], 'tether.unstretched_length_m', '> 0'),
    (['integrator.dt_s=0'], 'integrator.dt_s', '> 0'),
    (['integrator.dt_s=-1'], 'integrator.dt_s', '> 0'),
    (['initial_conditions.cone_angle_deg=90'], 'initial_conditions.cone_angle_deg', 'singular'),
    (['tether.model=rope'], 'tether.model', "one of 'tension_only'"),
    (['control.dt_s=0.15'], 'control.dt_s', 'whole multiple'),
    (['orbit.radius_m=7e6'], 'orbit', 'exactly one'),
    (['tether.unstretched_length_m=10'], 'tether.unstretched_length_m', 'metres'),
    (['control.controllers=[{law: warp_drive}]'], 'control.controllers[0].law', 'allowed'),
    (['control.controllers=[{law: thruster_half_spring, thrust_n: -2}]'],
     'control.controllers[0].thrust_n', '> 0'),
]


@pytest.mark.parametrize('overrides, field, allowed', CASES)
def test_rejected_with_field_value_and_allowed(overrides, field, allowed):
    with pytest.raises(ScenarioError) as e:
        load_scenario('tethers_lp40', overrides)
    text = str(e.value)
    assert field in text and allowed in text
    value = overrides[0].split('=', 1)[1]
    assert value.strip('[]{}').split(':')[-1].strip() in text


def test_tether_naming_missing_body():
    bad = {'extends': 'tethers_lp40', 'formation': {
        'topology': 'custom',
        'custom_bodies': [{'name': 'a', 'mass_kg': 100, 'position': [0.5, 0, 0]},
                          {'name': 'b', 'mass_kg': 100, 'position': [-0.5, 0, 0]}],
        'custom_tethers': [{'between': ['a', 'ghost']}]}}
    with pytest.raises(ScenarioError) as e:
        load_scenario(bad)
    assert "formation.custom_tethers[0].between: 'ghost' is not a body" in str(e.value)


@pytest.mark.parametrize('parent, problem', [
    (True, "extends: True should be a preset name or a scenario file"),
    ('', "extends: '' should be a preset name or a scenario file"),
    ('no\x00such', "is neither a file nor a preset"),
])
def test_what_a_scenario_extends_must_name_a_preset_or_file(parent, problem):
    with pytest.raises(ScenarioError) as e:
        load_scenario({'extends': parent, 'duration': 10.0})
    assert problem in str(e.value)


def test_every_preset_validates():
    presets = list_presets()
    for name in ('free_flight_lp40', 'free_flight_lp25', 'free_flight_lp60', 'free_flight_lp70',
                 'full_springs_lp40', 'full_springs_lp60', 'tethers_lp40', 'nonlinear_tethers_lp40',
                 'tethers_optimized_lp40', 'has4_thomson', 'ring6_thomson', 'chas7_thomson',
                 'tethers_lp140', 'verification_thomson', 'half_spring_lp40', 'programmed_reels_lp40',
                 'constant_tension_lp40'):
        assert name in presets
    for name in presets:
        load_scenario(name)


def test_set_overrides_any_field():
    s = load_scenario('tethers_lp40', ['duration=600', 'tether.stiffness=2', 'formation.bodies=6'])
    assert s['duration'] == 600.0 and s['tether']['stiffness'] == 2.0 and s['formation']['bodies'] == 6


def test_schema_doc_is_current():
    from pathlib import Path

    from tether_sim.scenario.docs import schema_markdown
    doc = Path(__file__).resolve().parents[1] / 'docs' / 'scenarios.md'
    assert doc.read_text() == schema_markdown(), 'regenerate with: tether scenarios --schema > docs/scenarios.md'
