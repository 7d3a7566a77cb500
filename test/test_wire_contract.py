"""The wire contract without a ROS graph: exact round trips, stamps, names, manifests."""
import dataclasses

import numpy as np
import pytest
from rclpy.serialization import deserialize_message, serialize_message
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState

from tether_sim.core.snapshot import Command
from tether_msgs_py import cdr, conversions as cv, parts, topics
from tether_msgs_py.description import Description
from tether_msgs_py.lockstep import FAILED, Manifest, status_message, status_of
from tether_msgs_py.markers import SLACK, TAUT, formation_markers
from visualization_msgs.msg import MarkerArray
from tether_msgs_py.metrics import metric_messages, metrics_from_message, metrics_message
from tether_msgs_py.stamps import (seconds_to_ns, stamp_ns, stamp_seconds, step_of, step_time,
                                   to_stamp)
from wire_fixtures import (CONTROL_DT, TETHERS as TETHER_NAMES, command_messages, decoded_markers, describe,
                           formation_snapshot, rigid_snapshot, state_messages, wire_of)


def assert_same_snapshot(a, b):
    for name in a.__dataclass_fields__:
        x, y = getattr(a, name), getattr(b, name)
        if isinstance(x, np.ndarray):
            assert x.shape == y.shape and x.dtype.kind == y.dtype.kind, name
            assert np.array_equal(x, y), name
        else:
            assert x == y, name


def through_wire(msgs):
    """Serialize and deserialize as DDS would, so the test sees what a subscriber gets."""
    return {t: deserialize_message(serialize_message(m), type(m)) for t, m in msgs.items()}


def received(msgs):
    """The parts a receiver gets: read from raw CDR (the nodes' path) and from message objects
    (anyone else's path); the two must agree exactly."""
    raw = {t: parts.decode(type(m), serialize_message(m)) for t, m in msgs.items()}
    objects = {t: parts.of_message(m) for t, m in through_wire(msgs).items()}
    for t in msgs:
        for a, b in zip(raw[t], objects[t]):
            assert np.array_equal(a, b), t
    return raw


def test_formation_snapshot_round_trips_exactly():
    snap = formation_snapshot()
    desc = describe(snap, controllers=('c1',))
    wire = cv.wire_for(desc.kind)
    got = received(state_messages(snap))
    assert set(got) == set(wire.state_types(desc))
    assert_same_snapshot(wire.snapshot_from_parts(desc, got), snap)
    assert wire.snapshot_from_parts(desc, got).tether_slack.tolist() == [True, False, False]


def test_one_step_shares_one_stamp_and_frames_are_named():
    snap = formation_snapshot(step=12)
    msgs = state_messages(snap)
    assert {stamp_ns(m.header.stamp) for m in msgs.values()} == {seconds_to_ns(snap.t)}
    odom = msgs[topics.odom('sat2')]
    assert (odom.header.frame_id, odom.child_frame_id) == ('eci', 'sat2')
    assert odom.pose.pose.position.y == snap.position[1, 1]
    assert odom.twist.twist.linear.z == snap.velocity[1, 2]


def test_snapshot_message_carries_the_views_values_and_what_was_held():
    snap = formation_snapshot(step=5)
    held = np.arange(9.0).reshape(3, 3) - 4.5
    previous = formation_snapshot(step=4)   # the reels' rate is over the interval since it
    rate = (snap.unstretched_length - previous.unstretched_length) / CONTROL_DT
    msgs = state_messages(snap, previous, held)
    state = msgs[topics.STATE]
    assert tuple(state.name) == ('sat1/x', 'sat1/y', 'sat1/z', 'sat2/x', 'sat2/y', 'sat2/z', 'sat3/x', 'sat3/y',
                                 'sat3/z', *TETHER_NAMES, *(f'{t}/reel' for t in TETHER_NAMES))
    joint = dict(zip(state.name, zip(state.position, state.velocity, state.effort)))
    odom = msgs[topics.odom('sat2')]
    assert joint['sat2/y'] == (odom.pose.pose.position.y, odom.twist.twist.linear.y, held[1, 1])
    tethers, reels = msgs[topics.TETHERS], msgs[topics.REELS_STATE]
    assert joint['tether23'] == (tethers.position[1], tethers.velocity[1], tethers.effort[1])
    assert joint['tether23/reel'] == (reels.position[1], rate[1], tethers.effort[1])
    assert len({stamp_ns(m.header.stamp) for m in msgs.values()}) == 1


def test_snapshot_message_without_history_holds_zeros():
    state = state_messages(formation_snapshot(step=0))[topics.STATE]
    assert not any(state.effort[:9]) and not any(state.velocity[12:])


@pytest.mark.parametrize('snap', [formation_snapshot(), rigid_snapshot(rotors=0), rigid_snapshot(rotors=3)],
                         ids=['formation', 'rigid', 'rigid_rotors'])
def test_written_bytes_are_what_rclpy_serializes(snap):
    """The CDR the nodes publish is what rclpy makes of the same message, but for bytes CDR
    leaves free: alignment padding (Fast CDR skips it unwritten, ours is zero) and the tail
    rclpy adds after the last field (its size estimate reserves alignment an empty sequence
    never takes)."""
    model = wire_of(snap)
    desc = describe(snap)
    outputs = model.command_kinds
    cmd = Command(thrust=np.ones((3, 3)) / 3, unstretched_length=np.full(3, 1e4 / 7), torque=np.ones(3) / 7)
    wire = {**model.state_wire(snap), **cv.command_wire(cmd, snap.t, desc, outputs),
            '/clock': cdr.clock(seconds_to_ns(snap.t))}
    types = {**model.state_types(desc), **cv.command_types(desc, outputs), '/clock': Clock}
    for topic, data in wire.items():
        theirs = serialize_message(deserialize_message(data, types[topic]))
        assert 0 <= len(theirs) - len(data) <= 16, topic
        differ = [i for i, (a, b) in enumerate(zip(theirs, data)) if a != b]
        assert all(data[i] == 0 for i in differ), topic
    assert deserialize_message(wire['/clock'], Clock).clock == to_stamp(snap.t)


def test_joint_state_in_another_order_is_reordered():
    snap = formation_snapshot()
    desc = describe(snap, CONTROL_DT)
    msgs = state_messages(snap)
    state = msgs[topics.STATE]
    perm = list(reversed(range(len(state.name))))
    msgs[topics.STATE] = JointState(header=state.header, name=[state.name[i] for i in perm],
                                    position=[state.position[i] for i in perm],
                                    velocity=[state.velocity[i] for i in perm],
                                    effort=[state.effort[i] for i in perm])
    assert_same_snapshot(cv.formation_snapshot(desc, received(msgs)), snap)


def test_names_read_again_from_known_bytes_are_the_names_sent():
    """The decoder recognises name blocks it parsed before; names that share a prefix, come
    in another order or are cut short must still read as what was sent."""
    def names_of(names):
        return parts.decode(JointState, serialize_message(JointState(name=names))).name
    for names in (['a', 'b'], ['a', 'b', 'c'], ['a'], ['b', 'a'], [], ['a', 'b'], ['ab']):
        assert names_of(names) == tuple(names)
    cut = serialize_message(JointState(name=['a', 'b', 'c']))
    with pytest.raises(parts.MalformedMessage):
        parts.decode(JointState, cut[:len(cut) - 30])


@pytest.mark.parametrize('rotors', [0, 3])
def test_rigid_body_snapshot_round_trips_exactly(rotors):
    snap = rigid_snapshot(rotors=rotors)
    desc = describe(snap, CONTROL_DT)
    got = received(state_messages(snap))
    assert set(got) == set(cv.WIRES[desc.kind].state_types(desc))
    assert_same_snapshot(cv.WIRES[desc.kind].snapshot_from_parts(desc, got), snap)


def test_non_little_endian_cdr_is_refused_not_misread():
    data = bytearray(serialize_message(state_messages(formation_snapshot())[topics.TETHERS]))
    data[1] = 0   # CDR_BE
    with pytest.raises(ValueError, match='little-endian'):
        parts.decode(JointState, bytes(data))


def test_description_round_trips():
    snap = formation_snapshot()
    desc = describe(snap, CONTROL_DT, ('a', 'b'), scenario={'x': [0.1, 1e-300]})
    assert Description.from_msg(through_wire({'d': desc.to_msg()})['d']) == desc


def test_step_times_survive_stamps_exactly():
    for k in [0, 1, 3, 7, 10**5, 123_456_789]:
        t = step_time(k, CONTROL_DT)
        assert stamp_seconds(to_stamp(t)) == t
        assert step_of(stamp_ns(to_stamp(t)), CONTROL_DT) == k


@pytest.mark.parametrize('outputs', [('thrust',), ('body_thrust',), ('reels',), ('torque',), ('thrust', 'reels'),
                                     ('body_thrust', 'reels')])
def test_commands_round_trip_exactly(outputs):
    snap = formation_snapshot()
    desc = describe(snap, CONTROL_DT)
    rng = np.random.default_rng(3)
    cmd = Command(thrust=rng.standard_normal((3, 3)) if {'thrust', 'body_thrust'} & set(outputs) else None,
                  unstretched_length=rng.random(3) * 1e4 if 'reels' in outputs else None,
                  torque=rng.standard_normal(3) if 'torque' in outputs else None)
    got = received(command_messages(cmd, snap.t, desc, outputs))
    assert tuple(got) == cv.command_topics(desc, outputs)
    assert {p.ns for p in got.values()} == {seconds_to_ns(snap.t)}
    back = cv.command_from_parts(desc, got)
    for field in ('thrust', 'unstretched_length', 'torque'):
        x, y = getattr(cmd, field), getattr(back, field)
        assert (x is None and y is None) or np.array_equal(x, y), field


def test_absent_command_parts_still_send_a_neutral_message():
    desc = describe(formation_snapshot(), CONTROL_DT)
    msgs = command_messages(Command(), 0.0, desc, ('thrust', 'reels'))
    assert len(msgs) == 2
    back = cv.command_from_parts(desc, received(msgs))
    assert np.array_equal(back.thrust, np.zeros((3, 3))) and back.unstretched_length is None


def test_reel_command_for_unknown_tether_is_rejected():
    desc = describe(formation_snapshot(), CONTROL_DT)
    bad = JointState(name=['tether12', 'tether99'], position=[1.0, 2.0])
    with pytest.raises(ValueError, match='tether99'):
        cv.command_from_parts(desc, received({topics.REELS_COMMAND: bad}))


def test_reel_command_without_positions_is_rejected():
    desc = describe(formation_snapshot(), CONTROL_DT)
    bad = JointState(name=list(desc.tether_names))
    with pytest.raises(ValueError, match='3 names but 0 position'):
        cv.command_from_parts(desc, received({topics.REELS_COMMAND: bad}))


def test_markers_tell_taut_from_slack():
    snap = formation_snapshot()
    lines = decoded_markers(snap)[1]
    assert len(lines.points) == 2 * len(snap.tether_names)
    rgba = [tuple(np.float32((c.r, c.g, c.b, c.a))) for c in lines.colors]
    assert rgba[0::2] == [tuple(np.float32(SLACK if s else TAUT)) for s in snap.tether_slack]
    assert SLACK != TAUT


@pytest.mark.parametrize('slack', [(False, True, False), (True, True, True)])
def test_marker_bytes_are_what_rclpy_serializes(slack):
    """As for the state topics: rclpy's bytes of the decoded MarkerArray are ours but for
    padding and its tail."""
    snap = formation_snapshot()
    snap = dataclasses.replace(snap, tether_slack=np.array(slack))
    data = formation_markers(snap)
    theirs = serialize_message(deserialize_message(data, MarkerArray))
    assert 0 <= len(theirs) - len(data) <= 16
    assert all(data[i] == 0 for i, (a, b) in enumerate(zip(theirs, data)) if a != b)


def test_metrics_round_trip_and_have_plot_topics():
    values = {'spin_axis_drift_max_deg': 1.2345678901234567, 'delta_v_total': 390.0}
    assert metrics_from_message(metrics_message(1.5, values)) == values
    assert metric_messages(values)['/monitor/metric/delta_v_total'].data == 390.0


def test_manifest_and_status_round_trip():
    m = Manifest('half_spring', ('/formation/sat1/thrust_command', '/formation/reels/command'))
    assert Manifest.from_msg(m.to_msg()) == [m]
    status = status_of(status_message(FAILED, 0.3, 3, 'boom', missing='x'))
    assert status == {'message': 'boom', 'state': FAILED, 'step': '3', 't': '0.3', 'missing': 'x'}
