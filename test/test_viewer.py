"""Watching a run live (issue 16): /tf frames and the Foxglove viewer, over real DDS between real
processes on the session's domain, with a real WebSocket client (the `websockets` package)."""
import json
import os
import signal
import socket
import sys
import threading
import time

import numpy as np
import pytest
from rclpy.serialization import deserialize_message
from websockets.exceptions import ConnectionClosed

from foxglove_client import FoxgloveClient, free_port, protobuf_class
from node_suite import assert_same_series, wire_series
from ros_helpers import refuse_in_pure_session, session_domain_id
from tether_msgs_py import conversions as cv, parts, tap, topics
from tether_msgs_py.description import Description
from tether_msgs_py.transforms import Transform, cone_angle, matrix
from tether_sim.core.metrics import orbit_and_strobo
from tether_sim.launch import Launch
from tether_sim.recording import msg_definitions, qos_yaml
from tether_sim.recording.reader import RecordingReader
from tether_sim.runner import run
from tether_sim.scenario import load_scenario
from tether_sim.view.server import PLOT_TOPIC, SCENE_TOPIC

pytestmark = pytest.mark.ros   # launches: not in `make test-fast`

SCENARIO, OVERRIDES = 'half_spring_lp40', ['duration=1200']   # 12,000 lockstep steps: seconds of watching



def make_launch(tmp_path, overrides=OVERRIDES, record=True, view=None) -> Launch:
    refuse_in_pure_session('a launch')
    os.environ['TETHER_DOMAIN_ID'] = str(session_domain_id())
    return Launch(load_scenario(SCENARIO, list(overrides)), quiet=True, view=view,
                  record=str(tmp_path / 'run.mcap') if record else None)


class Watcher(threading.Thread):
    """A Foxglove client that subscribes to every channel as it is advertised and reads until
    the viewer goes away; ``stall`` stops reading after subscribing (a stalled socket)."""

    def __init__(self, port: int, stall: bool = False, wanted=(topics.STATE,)):
        super().__init__(daemon=True)
        self.port, self.stall, self.wanted = port, stall, wanted
        self.client, self.error, self.subscribed = None, None, threading.Event()

    def run(self) -> None:
        try:
            self.client = c = FoxgloveClient(f'ws://127.0.0.1:{self.port}', timeout=60)
            c.pump_until(lambda: all(c.got.channel(t) for t in self.wanted), 60, f'channels {self.wanted}')
            done: set[str] = set()
            while True:
                new = {ch['topic'] for ch in c.got.channels.values()} - done
                if new:
                    c.subscribe(sorted(new))
                    done |= new
                    self.subscribed.set()
                if self.stall:
                    return   # never reads again: the socket's buffers fill, the server must cope
                c.pump(0.2)
        except ConnectionClosed:
            pass
        except Exception as err:   # noqa: BLE001 - reported by the test
            self.error = err


def recorded(path) -> dict[str, list]:
    with RecordingReader(path) as reader:
        out: dict[str, list] = {}
        for m in reader.messages():
            out.setdefault(m.topic, []).append(m)
        return out


def stamp_of(msg):
    header = getattr(msg, 'header', None)
    return None if header is None else header.stamp.sec * 10 ** 9 + header.stamp.nanosec


def snapshots_by_stamp(messages, description):
    wire = cv.wire_for(description.kind)
    state_type = wire.snapshot_types(description)[topics.STATE]
    return {parts.decode(state_type, m.data).ns: wire.snapshot_from_parts(
        description, {topics.STATE: parts.decode(state_type, m.data)}) for m in messages[topics.STATE]}



@pytest.fixture(scope='module')
def watched(tmp_path_factory):
    """One lockstep run with --record and --view, and a client subscribed to everything."""
    tmp = tmp_path_factory.mktemp('watched')
    port = free_port()
    watcher = Watcher(port, wanted=(topics.STATE, topics.TF, topics.TF_STATIC, topics.odom('sat1')))
    watcher.start()
    launch = make_launch(tmp, view=port)
    result = launch.run()
    watcher.join(30)
    assert watcher.error is None, watcher.error
    messages = recorded(tmp / 'run.mcap')
    description = Description.from_msg(deserialize_message(messages[topics.DESCRIPTION][0].data,
                                                           msg_definitions.message_class('std_msgs/msg/String')))
    return result, launch, watcher.client.got, messages, description


def test_client_gets_server_info_and_every_topic_with_its_ros2msg_schema(watched):
    result, _, got, messages, description = watched
    assert result.exit_code == 0, result.failed
    assert 'time' in got.server_info['capabilities']
    run_topics = {*cv.wire_for(description.kind).state_types(description), *cv.command_types(description, ('thrust',)),
                  *(topics.thrust_applied(b) for b in description.body_names),
                  topics.CLOCK, topics.TF, topics.TF_STATIC, topics.DESCRIPTION, topics.STATUS,
                  topics.LOCKSTEP_READY, topics.MARKERS, topics.METRICS}
    assert run_topics <= set(messages), 'the recording is the reference: every one of these is in it'
    for topic in run_topics:
        channel = got.channel(topic)
        assert channel is not None, f'{topic} not advertised'
        type_name = messages[topic][0].type_name
        assert (channel['encoding'], channel['schemaEncoding'], channel['schemaName']) == ('cdr', 'ros2msg', type_name)
        assert channel['schema'] == msg_definitions.full_text(type_name)
    assert got.channel(SCENE_TOPIC)['schemaName'] == 'foxglove.SceneUpdate'
    assert got.channel(PLOT_TOPIC)['encoding'] == 'json'


def test_payloads_decode_to_the_recorded_messages(watched):
    assert watched[0].record_report["lost"] == {}
    # the viewer's feeds, the state and the commands again on views steps, are not recorded
    # twice, nor the tap that brought the recorder the run's per-step topics
    assert watched[0].record_report['excluded'] == sorted([tap.TOPIC, *(topics.throttled(t) for t in (
        topics.STATE, topics.THRUST_COMMAND))])
    assert not any(topics.is_throttled(t) for t in watched[3])
    _, _, got, messages, _ = watched
    compared = {}
    for topic, received in got.messages.items():
        channel = got.channel(topic)
        if channel is None or channel['encoding'] != 'cdr':
            continue
        cls = msg_definitions.message_class(channel['schemaName'])
        by_stamp = {}
        for m in messages.get(topic, []):
            by_stamp.setdefault(m.publish_time_ns, []).append(m.data)
        as_recorded = {m.data for m in messages.get(topic, [])}
        for _, payload in received:
            msg = deserialize_message(payload, cls)
            ns = stamp_of(msg)
            if ns is not None and ns in by_stamp:
                assert any(deserialize_message(d, cls) == msg for d in by_stamp[ns]), topic
            else:
                assert payload in as_recorded, f'{topic}: a message the run never recorded'
            compared[topic] = compared.get(topic, 0) + 1
    for topic in (topics.STATE, topics.TF, topics.odom('sat1'), topics.TETHERS, topics.CLOCK):
        assert compared.get(topic, 0) >= 5, (topic, compared)
    assert compared.get(topics.TF_STATIC) == 1   # latched: the client subscribed after it was published


def test_scene_shows_bodies_at_their_strobo_positions(watched):
    _, _, got, messages, description = watched
    cls = protobuf_class(got.channel(SCENE_TOPIC))
    snaps = snapshots_by_stamp(messages, description)
    beta0 = cone_angle(description)
    checked = 0
    for _, payload in got.messages[SCENE_TOPIC]:
        update = cls.FromString(payload)
        entities = {e.id: e for e in update.entities}
        bodies = entities['bodies']
        assert bodies.frame_id == topics.FRAME_STROBO
        snap = snaps[bodies.timestamp.seconds * 10 ** 9 + bodies.timestamp.nanos]
        _, _, r_s = orbit_and_strobo(snap, beta0)
        shown = np.array([[s.pose.position.x, s.pose.position.y, s.pose.position.z] for s in bodies.spheres])
        np.testing.assert_allclose(shown, r_s, rtol=0, atol=1e-6)
        colors = entities['tethers'].lines[0].colors if entities['tethers'].lines else []
        assert [c.r == 1.0 for c in colors[0::2]] == list(snap.tether_slack)   # orange = slack
        checked += 1
    assert checked >= 5


def test_sim_time_is_broadcast_and_follows_the_run(watched):
    _, _, got, messages, _ = watched
    end = messages[topics.CLOCK][-1].publish_time_ns
    assert len(got.times) >= 5 and got.times == sorted(got.times) and 0 < got.times[-1] <= end


def test_watched_run_equals_the_in_process_run(watched):
    result = watched[0]
    local = run(load_scenario(SCENARIO, OVERRIDES))
    assert_same_series(wire_series(result), local.series)
    assert result.summary['metrics'] == json.loads(json.dumps(local.metrics))


def test_recorded_tf_composes_to_the_core_strobo_positions(watched):
    _, _, _, messages, description = watched
    tf_type = msg_definitions.message_class('tf2_msgs/msg/TFMessage')
    (static,) = [deserialize_message(m.data, tf_type) for m in messages[topics.TF_STATIC]]
    profile = _channel_qos(watched[1].record, topics.TF_STATIC)
    assert profile[0]['durability'] == 'transient_local' and profile[0]['reliability'] == 'reliable'

    def transforms(msg):
        return {t.child_frame_id: Transform(t.header.frame_id, t.child_frame_id,
                                            (t.transform.translation.x, t.transform.translation.y,
                                             t.transform.translation.z),
                                            (t.transform.rotation.x, t.transform.rotation.y,
                                             t.transform.rotation.z, t.transform.rotation.w)) for t in msg.transforms}
    orbit_to_strobo = matrix(transforms(static)[topics.FRAME_STROBO])
    snaps = snapshots_by_stamp(messages, description)
    # One every views_every (10) steps: the recorder reads /tf.
    assert len(messages[topics.TF]) == (len(snaps) - 1) // 10 + 1
    for m in messages[topics.TF][::7]:
        msg = deserialize_message(m.data, tf_type)
        frames = transforms(msg)
        eci_from_strobo = matrix(frames[topics.FRAME_ORBIT]) @ orbit_to_strobo
        snap = snaps[stamp_of(msg.transforms[0])]   # a TFMessage has no header: each transform is stamped
        _, _, r_s = orbit_and_strobo(snap, cone_angle(description))
        for i, body in enumerate(description.body_names):
            assert frames[body].parent == topics.FRAME_ECI
            np.testing.assert_allclose((np.linalg.inv(eci_from_strobo) @ matrix(frames[body]))[:3, 3], r_s[i],
                                       rtol=0, atol=1e-6)


def _channel_qos(path, topic):
    with RecordingReader(path) as reader:
        for _ in reader.messages([topic]):
            pass
        channel = next(c for c in reader.channels.values() if c.topic == topic)
        return qos_yaml.load(channel.metadata['offered_qos_profiles'])


def rss_kb(pid: int) -> int:
    with open(f'/proc/{pid}/status') as f:
        return next(int(line.split()[1]) for line in f if line.startswith('VmRSS'))


def test_a_stalled_client_costs_the_run_nothing_and_the_viewer_stays_bounded(tmp_path, ros_processes):
    """Also: watched, the viewer reads the state and the controller's commands from their
    throttled copies, no topic of every step."""
    port = free_port()
    watcher = Watcher(port, stall=True, wanted=(topics.STATE, topics.THRUST_COMMAND))
    watcher.start()
    overrides = ['duration=1000']   # 10,000 steps: tens of seconds of a stalled socket
    launch = make_launch(tmp_path, overrides, record=False, view=port)
    watched_topics = {topics.STATE: 2, topics.throttled(topics.STATE): 1,   # once the run's readers are all in
                      topics.THRUST_COMMAND: 1, topics.throttled(topics.THRUST_COMMAND): 1}
    probe = ros_processes.python('probe', 'test/subscribers_probe.py', '1.0',
                                 *(f'{t}={n}' for t, n in watched_topics.items()))
    samples = []

    def sample():
        watcher.subscribed.wait(120)
        while launch.nodes.get('simulator') and launch.nodes['simulator'].proc.poll() is None:
            try:
                samples.append(rss_kb(launch.nodes['viewer'].proc.pid))
            except (OSError, StopIteration):
                return
            time.sleep(0.5)
    sampler = threading.Thread(target=sample, daemon=True)
    sampler.start()
    result = launch.run()
    sampler.join(10)
    assert watcher.error is None, watcher.error
    assert result.exit_code == 0, result.failed
    local = run(load_scenario(SCENARIO, overrides))
    assert_same_series(wire_series(result), local.series)
    summary = json.loads(next(line for line in launch.nodes['viewer'].output().splitlines()
                              if line.startswith('VIEWER_SUMMARY ')).split(' ', 1)[1])
    for topic in (topics.STATE, topics.THRUST_COMMAND):   # decimated, counted
        assert summary[topic]['dropped'] > summary[topic]['forwarded'] > 0, (topic, summary[topic])
    readers = {topic: json.loads(probe.wait_for_line(rf'SUBSCRIBERS_OF {topic} (.*)', timeout=60).group(1))
               for topic in watched_topics}
    assert readers == {topics.STATE: sorted(['monitor', 'thruster_half_spring']),
                       topics.throttled(topics.STATE): ['viewer'],
                       topics.THRUST_COMMAND: ['simulator'],
                       topics.throttled(topics.THRUST_COMMAND): ['viewer']}
    assert len(samples) >= 6, samples
    half = len(samples) // 2
    assert max(samples[half:]) - max(samples[:half]) < 20_000, samples   # kB: no growth while stalled


def test_port_taken_is_named_and_the_run_goes_on_without_the_viewer(tmp_path):
    with socket.socket() as taken:
        taken.bind(('127.0.0.1', 0))
        taken.listen()
        port = taken.getsockname()[1]
        launch = make_launch(tmp_path, ['duration=100'], record=False, view=port)
        result = launch.run()
    assert result.exit_code == 0 and 'viewer' not in result.failed
    out = launch.nodes['viewer'].output()
    assert f'error: viewer: cannot serve Foxglove on 127.0.0.1:{port}' in out and 'in use' in out
    assert launch.nodes['viewer'].proc.returncode == 1


def test_viewer_killed_mid_run_does_not_stop_the_run(tmp_path):
    port = free_port()
    watcher = Watcher(port)
    watcher.start()
    overrides = ['duration=600']
    launch = make_launch(tmp_path, overrides, record=False, view=port)

    killed_mid_run = threading.Event()

    def kill():
        watcher.subscribed.wait(120)
        time.sleep(0.5)
        os.killpg(launch.nodes['viewer'].proc.pid, signal.SIGKILL)
        if launch.nodes['simulator'].proc.poll() is None:
            killed_mid_run.set()
    threading.Thread(target=kill, daemon=True).start()
    result = launch.run()
    assert result.exit_code == 0, result.failed
    assert killed_mid_run.is_set()
    assert launch.nodes['viewer'].proc.returncode == -signal.SIGKILL
    assert_same_series(wire_series(result), run(load_scenario(SCENARIO, overrides)).series)


def test_a_viewer_without_clients_reads_no_step(tmp_path, ros_processes):
    """Unwatched, the viewer subscribes to none of the per-step topics: the simulator's state goes
    to the controller and the monitor only (each reader is a delivery per step)."""
    launch = make_launch(tmp_path, ['duration=1000'], record=False, view=free_port())   # 10,000 steps
    probe = ros_processes.python('probe', 'test/subscribers_probe.py', '2.0', f'{topics.STATE}=2')
    result = launch.run()
    assert result.exit_code == 0, result.failed
    names = json.loads(probe.wait_for_line(rf'SUBSCRIBERS_OF {topics.STATE} (.*)', timeout=60).group(1))
    assert 'viewer' in launch.nodes and names == sorted(['monitor', 'thruster_half_spring'])


def test_a_nice_out_of_range_is_named(ros_processes):
    viewer = ros_processes.start('viewer', sys.executable, '-m', 'tether_sim.nodes.viewer', '--ros-args',
                                 '-p', f'port:={free_port()}', '-p', 'nice:=25')
    assert viewer.wait(timeout=60) == 1
    assert 'error: viewer: parameter nice: 25; allowed: a whole number 0-19' in viewer.output
