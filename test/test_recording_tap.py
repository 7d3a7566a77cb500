"""The recording tap between real processes (tether_msgs_py.tap): with ``--record`` the recorder
reads no per-step topic over DDS (the graph shows it), and still records every message of the
run, each at the sim time of its step, under lockstep and realtime pacing alike."""
import json
import os

import pytest
from rclpy.serialization import deserialize_message

from ros_helpers import refuse_in_pure_session, session_domain_id
from test_viewer import recorded, stamp_of
from tether_msgs_py import conversions as cv, tap, topics
from tether_msgs_py.description import Description
from tether_sim.launch import Launch
from tether_sim.recording import msg_definitions
from tether_sim.scenario import load_scenario

pytestmark = pytest.mark.ros


def launch(tmp_path, scenario: str, overrides: list[str], **options):
    refuse_in_pure_session('a launch')
    os.environ['TETHER_DOMAIN_ID'] = str(session_domain_id())
    path = tmp_path / 'run.mcap'
    result = Launch(load_scenario(scenario, overrides), quiet=True, record=str(path), **options).run()
    assert result.exit_code == 0, result.failed
    return result, recorded(path)


def description_of(messages) -> Description:
    return Description.from_msg(deserialize_message(messages[topics.DESCRIPTION][0].data,
                                                    msg_definitions.message_class('std_msgs/msg/String')))


def assert_every_message_recorded_once(result, messages, description):
    report = result.record_report
    assert report['finished'] and report['lost'] == {}, report
    assert tap.TOPIC in report['excluded'] and tap.TOPIC not in messages
    for topic in description.tapped:   # counted by their publishers, the simulator or a controller
        counts = report['topics'].get(topic, {'recorded': 0, 'published': 0})   # a command topic nobody used
        assert counts['recorded'] == counts['published'] == len(messages.get(topic, ())), topic


def test_the_recorder_reads_no_topic_of_every_step_and_records_each_at_its_step(tmp_path, ros_processes):
    wanted = {topics.STATE: 2, topics.THRUST_COMMAND: 1, topics.CLOCK: 0, tap.TOPIC: 1}
    probe = ros_processes.python('probe', 'test/subscribers_probe.py', '1.0',
                                 *(f'{t}={n}' for t, n in wanted.items()))
    result, messages = launch(tmp_path, 'half_spring_lp40', ['duration=300'])
    readers = {t: json.loads(probe.wait_for_line(rf'SUBSCRIBERS_OF {t} (.*)', timeout=60).group(1)) for t in wanted}
    assert readers == {topics.STATE: ['monitor', 'thruster_half_spring'], topics.THRUST_COMMAND: ['simulator'],
                       topics.CLOCK: [], tap.TOPIC: ['recorder']}
    description = description_of(messages)
    assert topics.STATE in description.tapped and topics.THRUST_COMMAND in description.tapped
    assert_every_message_recorded_once(result, messages, description)
    steps = result.simulator['steps']
    assert len(messages[topics.STATE]) == len(messages[topics.CLOCK]) == steps + 1   # step 0 included
    assert len(messages[topics.THRUST_COMMAND]) == steps + 1   # the replies to the last step too
    for topic in (topics.STATE, topics.THRUST_COMMAND, topics.CLOCK, topics.odom('sat1')):   # each at its step's time
        cls = msg_definitions.message_class(description.tapped[topic])
        for m in messages[topic]:
            msg = deserialize_message(m.data, cls)
            assert m.log_time_ns == (stamp_of(msg) if topic != topics.CLOCK else
                                     msg.clock.sec * 10 ** 9 + msg.clock.nanosec), topic


def test_a_realtime_run_of_reels_is_recorded_whole(tmp_path):
    """Other pacing, other command kind: the programmed reels' commands at 50 x real time."""
    result, messages = launch(tmp_path, 'programmed_reels_lp40', ['duration=300'], realtime=50.0)
    description = description_of(messages)
    reels = set(cv.command_types(description, (cv.REELS,)))
    assert reels and reels <= set(description.tapped)
    assert_every_message_recorded_once(result, messages, description)   # as many commands as were sent
    assert len(messages[topics.STATE]) == result.simulator['steps'] + 1
    assert all(messages[t] for t in reels)
