"""Live-tunable gains (issue 13): every number of a law's entry is a ROS 2 parameter of its
controller node; a SetParameters call changes it from the next step, logged with that step, and a
value out of range is refused with the reason while the law keeps its old value; the recording's
/parameter_events say when, and the analysis reads it back."""
import json
import re
import signal
import sys

import numpy as np
import pytest

from node_suite import node_argv
from tether_sim.models.formation import load_series
from tether_sim.nodes.recorder import recorder_arguments
from tether_sim.postprocess.recording import read_recording
from tether_sim.scenario import load_scenario

pytestmark = pytest.mark.ros

SCENARIO, DURATION = 'half_spring_lp40', 'duration=2000'


def test_a_gain_changed_through_set_parameters_acts_from_the_next_step_and_a_bad_one_is_refused(
        ros_processes, tmp_path):
    series_path, record = tmp_path / 'series.npz', tmp_path / 'run.mcap'
    sim = ros_processes.start('simulator', *node_argv('tether_sim.nodes.simulator', SCENARIO, DURATION,
                                                      params=['followers:=2', 'recorders:=1', 'step_timeout:=30.0']))
    recorder = ros_processes.start('recorder', sys.executable, '-m', 'tether_sim.nodes.recorder',
                                   *recorder_arguments(str(record), load_scenario(SCENARIO, [DURATION]).data,
                                                                      tap=True))
    recorder.wait_for_line('recording every topic', timeout=60)
    monitor = ros_processes.start('monitor', *node_argv('tether_sim.nodes.monitor', SCENARIO, DURATION,
                                              params=[f'series_path:={series_path}']))
    ctl = ros_processes.start('controller', *node_argv('tether_control.nodes.controller', SCENARIO, DURATION,
                                                       params=['law:=thruster_half_spring']))
    sim.wait_for_line(r'^PROGRESS ', timeout=120)   # well under way: the half-spring has fired (from step 66)
    setter = ros_processes.python('set', 'test/set_parameters.py', 'thruster_half_spring',
                                  'thrust_n=-1.0', 'thrust_n=0.125')
    assert setter.wait(timeout=90) == 0
    refused, accepted = (json.loads(line.split(' ', 1)[1]) for line in setter.lines if line.startswith('SET_RESULT'))
    assert not refused['successful'] and 'thrust_n: -1.0 is out of range; allowed: a number > 0' in refused['reason']
    assert accepted['successful']
    assert sim.wait(timeout=300) == 0, sim.output[-3000:] + ctl.output[-3000:]
    ctl.wait(timeout=60)
    assert monitor.wait(timeout=120) == 0
    recorder.signal(signal.SIGINT)   # as the launcher ends it: the file is finished
    assert recorder.wait(timeout=60) == 0
    change = re.search(r'law parameters thrust_n 2\.0 -> 0\.125 from step (\d+)', ctl.output)
    assert change and 'refused: thrust_n: -1.0 is out of range' in ctl.output
    first = int(change.group(1))
    series, _ = load_series(series_path)
    force = np.linalg.norm(series.thrust[:-1], axis=2).max(axis=1)   # per interval, the largest body's
    # A body fires F_t for one of its tethers, less than 2 F_t for both.
    assert force[:first].max() >= 2.0 - 1e-9                                 # the old F_t up to the change
    assert 0.0 < force[first:].max() <= 2 * 0.125                              # only the new one from then on
    notes = read_recording(str(record)).result().notes()   # what `tether analyze` prints and the report boxes
    change_note = next(n for n in notes if n.startswith('parameter thrust_n of thruster_half_spring set to 0.125'))
    t_change = float(re.search(r'at t = (\S+) s', change_note).group(1))
    # Stamped with the recorder's sim time as it took the event: never ahead of the run, a few
    # steps behind at most (measured 0.4 s: the recorder takes messages in batches).
    assert first * 0.1 - 5.0 <= t_change <= first * 0.1 + 1e-9
