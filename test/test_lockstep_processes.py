"""The lockstep protocol over real DDS between real processes (toy dynamics, test_only)."""
import json
import signal

import pytest

TOY = 'test/toy_lockstep.py'
pytestmark = pytest.mark.timeout(120)


STATE = ('step', 't', 'position', 'velocity', 'unstretched')


def result(proc, tag, timeout=60.0):
    return json.loads(proc.wait_for_line(rf'^{tag} (.*)$', timeout).group(1))


def state(res):
    return {k: res[k] for k in STATE}


def inprocess(procs, steps):
    return result(procs.python('inprocess', TOY, 'inprocess', '--steps', str(steps)), 'INPROCESS_RESULT')


def test_lockstep_equals_in_process_run_bit_for_bit_every_time(ros_processes):
    steps = 300
    expected = inprocess(ros_processes, steps)
    for _ in range(2):
        monitor = ros_processes.python('monitor', TOY, 'monitor')
        controller = ros_processes.python('controller', TOY, 'controller')
        sim = ros_processes.python('sim', TOY, 'sim', '--steps', str(steps))
        got = result(sim, 'SIM_RESULT')
        assert sim.wait() == 0 and controller.wait() == 0 and monitor.wait() == 0
        stats = got['stats']
        assert state(got) == state(expected)
        assert stats['steps'] == steps and stats['stale'] == 0 and stats['early'] == 0
        seen = result(monitor, 'MONITOR_RESULT')
        assert seen['steps'] == list(range(steps + 1)) and state(seen['last']) == state(expected)
        assert result(controller, 'CONTROLLER_RESULT')['replies'] >= steps


def test_two_controllers_split_the_actuators(ros_processes):
    steps = 50
    names = 'thrusters,reels'
    expected = inprocess(ros_processes, steps)   # one law for both kinds ...
    ros_processes.python('thrusters', TOY, 'controller', '--name', 'thrusters', '--outputs', 'thrust')
    ros_processes.python('reels', TOY, 'controller', '--name', 'reels', '--outputs', 'reels')
    sim = ros_processes.python('sim', TOY, 'sim', '--steps', str(steps), '--controllers', names)
    got = result(sim, 'SIM_RESULT')
    assert state(got) == state(expected)         # ... equals the same law split over two nodes
    assert sim.wait() == 0


def test_killed_controller_stops_the_run_naming_controller_and_topic(ros_processes):
    controller = ros_processes.python('controller', TOY, 'controller', '--die-at-step', '40')
    sim = ros_processes.python('sim', TOY, 'sim', '--steps', '1000', '--step-timeout', '1.5')
    controller.wait_for_line('CONTROLLER_DYING')
    assert sim.wait(30) == 1
    error = sim.wait_for_line(r"^error: lockstep: no command from controller 'toy_ctl' on (\S+) for step 40")
    assert error.group(1) in ('/formation/sat1/thrust_command', '/formation/reels/command')
    assert '/formation/reels/command' in sim.output


def test_missing_controller_is_named_at_startup(ros_processes):
    sim = ros_processes.python('sim', TOY, 'sim', '--controllers', 'toy_ctl,nobody')
    ros_processes.python('controller', TOY, 'controller')
    sim.wait_for_line(r"controller\(s\) \['nobody'\] never announced", timeout=60)


@pytest.mark.parametrize('sig', [signal.SIGINT, signal.SIGTERM])
def test_signals_end_every_node_cleanly(ros_processes, sig):
    monitor = ros_processes.python('monitor', TOY, 'monitor')
    controller = ros_processes.python('controller', TOY, 'controller')
    sim = ros_processes.python('sim', TOY, 'sim', '--steps', '100000000')
    for proc, tag in ((sim, 'SIM_READY'), (controller, 'CONTROLLER_READY'), (monitor, 'MONITOR_READY')):
        proc.wait_for_line(tag)
    for proc in (sim, controller, monitor):
        proc.signal(sig)
        assert proc.wait(15) == 130
        assert not proc.alive()
    assert 'Traceback' not in sim.output + controller.output + monitor.output


def test_realtime_pacing_follows_the_wall_clock_with_latest_commands(ros_processes):
    ros_processes.python('controller', TOY, 'controller')
    sim = ros_processes.python('sim', TOY, 'sim', '--steps', '20', '--pacing', 'realtime', '--rate', '4')
    got = result(sim, 'SIM_RESULT')
    assert got['step'] == 20 and sim.wait() == 0
    # the first steps may run before the controller's first reply arrived: held, never lost
    assert set(got['stats']['held']) <= {'toy_ctl'}
