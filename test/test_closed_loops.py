"""Each controller closing its loop over ROS 2 in lockstep (issue 4), and the baseline half-spring
run recorded to MCAP (issue 5): real processes, real DDS, the session's own domain.

The half-spring run is the first 1,500 s of the dissertation's 10,000 s at a 0.1 s control
interval (15,000 lockstep steps, the half-spring firing from step 66 on), shared by the closed-loop
and the recording tests; `make demo` records the whole 10,000 s.
"""
import json

import numpy as np
import pytest
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory

from node_suite import launch, wire_series
from tether_sim.postprocess.recording import read_recording
from tether_sim.scenario.profiles import free_flight_lengths
from tether_sim.scenario import load_scenario

pytestmark = pytest.mark.ros


@pytest.fixture(scope='module')
def half_spring(tmp_path_factory):
    record = tmp_path_factory.mktemp('rec') / 'half_spring_lp40.mcap'
    result = launch('half_spring_lp40', 'duration=1500', record=str(record))
    assert result.exit_code == 0, result.failed
    return result, record


def test_half_spring_holds_orientation_and_integrity(half_spring):
    m = half_spring[0].summary['metrics']
    assert m['spin_axis_drift_max_deg'] < 2.0
    assert m['tether_length_min_m'] >= 9900.0
    assert m['thruster_firings'] > 0 and m['delta_v_total_m_s'] > 0.0


def test_recording_holds_every_topic_and_every_message_published(half_spring):
    result, record = half_spring
    topics = result.record_report['topics']
    expected = {'/clock', '/simulator/description', '/simulator/status', '/lockstep/ready',
                '/formation/state', '/formation/thrust_command', '/formation/tethers', '/formation/reels/state',
                '/formation/markers', '/monitor/metrics', '/tf', '/tf_static',
                *(f'/formation/sat{i}/{k}' for i in (1, 2, 3) for k in ('odom', 'thrust_applied'))}
    assert expected <= set(topics)
    assert topics['/formation/state']['recorded'] == 15001
    # The views for tools every views_every (10) steps: steps 0, 10, ..., 15,000.
    assert topics['/formation/sat1/odom']['recorded'] == topics['/formation/markers']['recorded'] == 1501
    assert topics['/tf']['recorded'] == 1501 and topics['/tf_static']['recorded'] == 1
    for name, t in topics.items():
        if t['published'] is not None:
            assert t['recorded'] == t['published'], name
    assert sum(t['published'] is not None for t in topics.values()) >= len(expected) - 1


def test_recording_reads_and_decodes_with_the_mcap_libraries(half_spring):
    with open(half_spring[1], 'rb') as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        assert reader.get_header().profile == 'ros2'
        n = 0
        for schema, channel, message, decoded in reader.iter_decoded_messages(topics=['/formation/tethers']):
            assert list(decoded.name) == ['tether_sat1_sat2', 'tether_sat2_sat3', 'tether_sat3_sat1']
            n += 1
        assert n == 1501


def test_analyze_equals_the_monitor(half_spring):
    result, record = half_spring
    recorded = read_recording(record).result()
    assert recorded.recording.status.complete
    assert json.loads(json.dumps(recorded.metrics)) == result.summary['metrics']


def test_constant_tension_reels_in_and_reports_where_it_settled():
    result = launch('constant_tension_lp40')
    assert result.exit_code == 0, result.failed
    m = result.summary['metrics']
    final = m['unstretched_length_final_m']
    assert len(final) == 3 and max(final) < 5000.0          # reeled in from 10 km
    assert abs(m['spin_rate_ratio']) > 1.532 * 2              # shorter tethers spin faster
    assert 0.0 <= m['slack_fraction_late'] < 1.0
    print(f"constant tension: settled rho_o {[round(x) for x in final]} m, "
          f"slack {100 * m['slack_fraction_late']:.1f}% of the second half")


def test_programmed_reels_track_their_profile():
    scenario = load_scenario('programmed_reels_lp40')
    result = launch('programmed_reels_lp40')
    assert result.exit_code == 0, result.failed
    s = wire_series(result)
    t, profile = free_flight_lengths(scenario)
    target = np.array([np.interp(s.t[:-1], t, col) for col in profile.T]).T
    commanded = s.unstretched_length[1:]     # what the reels held after each command
    on_profile = np.isclose(commanded, target, rtol=0, atol=1e-9)
    in_deadband = np.abs(s.tether_length[:-1] - target) < 0.01
    assert (on_profile | in_deadband).all()
    assert on_profile.mean() > 0.5


def test_precession_torque_holds_the_symmetry_axis():
    result = launch('precession_torque_rigid', 'duration_orbits=1')
    assert result.exit_code == 0, result.failed
    m = result.summary['metrics']
    assert m['b3_nod_deg'] < 1e-3 and m['b3_shake_deg'] < 1e-3
    assert m['delta_v_total_m_s'] > 0.0


@pytest.mark.parametrize('thrusters', [(), ('actuators.thrusters.max_force_n=1.0',
                                               'actuators.thrusters.on_time_resolution_s=0.01',
                                               'actuators.thrusters.min_impulse_bit_n_s=0.06')],
                         ids=['exact thrust', 'pulses'])
def test_formation_keeping_as_its_own_node_equals_the_in_process_run(thrusters):
    """The free flyers' law as a ROS node (two orbits of thrusters_only_circular, J2), with exact
    thrust and through pulse-modulated thrusters with a minimum impulse bit (the simulator
    applies them, docs/plant.md): the monitor's metrics equal `tether run`'s, the tracking error
    and yearly delta-V included."""
    from tether_sim.runner import run
    overrides = ('duration=12000', *thrusters)
    result = launch('thrusters_only_circular', *overrides)
    assert result.exit_code == 0, result.failed
    wire = result.summary['metrics']
    local = run(load_scenario('thrusters_only_circular', list(overrides))).metrics
    for name in ('delta_v_per_year_m_s', 'tracking_error_max_m', 'delta_v_total_m_s'):
        assert wire[name] == pytest.approx(local[name], rel=1e-9)
    assert wire['tracking_error_max_m'] < 0.01 * 5774.0
