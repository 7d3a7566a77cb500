"""The node suite over real DDS between real processes (issue 4), on the session's own domain."""
import json
import signal
import sys
import time

import numpy as np
import pytest

from node_suite import assert_same_series, launch, node_argv, wire_series
from tether_sim import cli
from tether_sim.runner import run
from tether_sim.scenario import load_scenario

pytestmark = pytest.mark.ros


def test_lockstep_run_equals_in_process_run():
    overrides = ('duration=60',)
    nodes = launch('half_spring_lp40', *overrides)
    assert nodes.exit_code == 0, nodes.failed
    local = run(load_scenario('half_spring_lp40', list(overrides)))
    assert_same_series(wire_series(nodes), local.series)
    assert nodes.summary['metrics'] == json.loads(json.dumps(local.metrics))
    assert nodes.summary['steps'] == 600 and local.metrics['thruster_firings'] > 0


def test_hand_started_controller_drives_the_run_and_killing_it_stops_the_simulator(ros_processes):
    sim = ros_processes.start('simulator', *node_argv('tether_sim.nodes.simulator', 'half_spring_lp40',
                                                      params=['step_timeout:=2.0']))
    sim.wait_for_line('waiting for controllers')
    ctl = ros_processes.start('controller', *node_argv('tether_control.nodes.controller', 'half_spring_lp40',
                                                       params=['law:=thruster_half_spring']))
    # The run is under way, driven by this process (under load a controller took over 3 s to
    # announce itself: a fixed sleep killed it before the run began).
    sim.wait_for_line(r'^PROGRESS [1-9]', timeout=60)
    assert sim.alive() and ctl.alive()
    ctl.signal(signal.SIGKILL)
    assert sim.wait(timeout=30) == 1
    sim.wait_for_line(r"no command from controller 'thruster_half_spring' on /formation/thrust_command")


def test_realtime_pacing_keeps_sim_time_with_wall_time():
    """At four times real time, 60 s of sim time take 15 s of wall time."""
    result = launch('half_spring_lp40', 'duration=60', realtime=4.0)
    assert result.exit_code == 0, result.failed
    sim = result.simulator
    assert sim['t'] == 60.0
    # Measured at rate 1: wall - sim time 0.001-0.007 s in 4 such runs at a load of 15-18 beside a
    # busy loop per core; 1 % (0.15 s, six control intervals of 25 ms wall time) leaves the tail of a
    # loaded machine room.
    wall = sim['t'] / 4.0
    assert abs(sim['wall_s'] - wall) <= 0.01 * wall


def test_realtime_reports_overruns_when_a_controller_is_too_slow(ros_processes):
    sim = ros_processes.start('simulator', *node_argv('tether_sim.nodes.simulator', 'half_spring_lp40',
                                                      'duration=5', params=['pacing:=realtime', 'rate:=1.0']))
    sim.wait_for_line('waiting for controllers')
    ros_processes.start('slow', sys.executable, 'test/slow_controller.py', '--ros-args', '-p',
                        'scenario:=half_spring_lp40', '-p', "overrides:=['duration=5']", '-p', 'delay_s:=0.25')
    assert sim.wait(timeout=60) == 0
    summary = json.loads(sim.wait_for_line(r'SIMULATOR_SUMMARY (.*)').group(1))
    assert summary['held']['thruster_half_spring'] > 0
    assert summary['overruns'] + summary['held']['thruster_half_spring'] > 10


def test_every_node_runs_on_sim_time(ros_processes):
    from rclpy.parameter import Parameter  # noqa: F401  (rclpy is only needed by this test)
    names = ['simulator', 'thruster_half_spring', 'monitor']
    modules = ['tether_sim.nodes.simulator', 'tether_control.nodes.controller', 'tether_sim.nodes.monitor']
    params = [[], ['law:=thruster_half_spring'], []]
    for n, m, p in zip(names, modules, params):
        ros_processes.start(n, *node_argv(m, 'half_spring_lp40', 'duration=600', params=p))
    probe = ros_processes.start('probe', sys.executable, 'test/param_probe.py', *names)
    values = json.loads(probe.wait_for_line(r'USE_SIM_TIME (.*)', timeout=60).group(1))
    assert values == {n: True for n in names}


@pytest.mark.parametrize('signum', [signal.SIGINT, signal.SIGTERM])
def test_launch_stops_every_node_on_signal(ros_processes, signum):
    proc = ros_processes.start('launch', sys.executable, '-m', 'tether_sim.cli', 'launch', 'half_spring_lp40')
    proc.wait_for_line('launch: started')
    time.sleep(2.0)
    proc.proc.send_signal(signum)      # the launcher only, as a terminal's Ctrl-C would be
    assert proc.wait(timeout=60) == 130
    proc.wait_for_line(f'interrupted by {signal.Signals(signum).name}: stopping every node')


def test_lockstep_run_with_lumped_mass_tethers_equals_in_process_run():
    """The controller sees the end bodies (the beads travel on /formation/beads, which only the
    followers read), and the run is the in-process one to the bit, shape metrics included."""
    overrides = ('duration=60', 'tether.mass_kg=12', 'tether.beads=2', 'integrator.dt_s=null')
    nodes = launch('half_spring_lp40', *overrides)
    assert nodes.exit_code == 0, nodes.failed
    local = run(load_scenario('half_spring_lp40', list(overrides)))
    assert_same_series(wire_series(nodes), local.series)
    assert nodes.summary['metrics'] == json.loads(json.dumps(local.metrics))
    assert local.metrics['tether_bow_max_m'] > 0.0 and local.metrics['thruster_firings'] > 0


def test_recorded_lumped_run_gives_the_in_process_shape_metrics_live_and_from_the_file(tmp_path, capsys):
    """Method 3's preset over ROS with --record: the monitor's series (beads too) and metrics,
    and `tether analyze` of the recording, are the in-process run's."""
    overrides = ('duration=120',)
    record = tmp_path / 'beads.mcap'
    nodes = launch('lumped_tethers_lp40', *overrides, record=str(record))
    assert nodes.exit_code == 0, nodes.failed
    local = run(load_scenario('lumped_tethers_lp40', list(overrides)))
    series = wire_series(nodes)
    assert_same_series(series, local.series)
    assert np.array_equal(series.bead_position, local.series.bead_position)
    expected = json.loads(json.dumps(local.metrics))
    assert nodes.summary['metrics'] == expected and expected['tether_bow_max_m'] > 0.0
    assert cli.main(['analyze', str(record), '--json']) == 0
    assert json.loads(capsys.readouterr().out)['metrics'] == expected
