"""Lumped-mass tethers on the wire: /formation/beads (encode, decode, who reads it), their
markers, and the shape metrics of a recording equal to the in-process run's."""
import dataclasses
import json

import numpy as np
from rclpy.serialization import deserialize_message, serialize_message
from sensor_msgs.msg import JointState
from visualization_msgs.msg import Marker

from recorded_runs import write_formation_recording
from test_wire_contract import assert_same_snapshot, received
from tether_msgs_py import conversions as cv, topics
from tether_msgs_py.assembler import SnapshotAssembler
from tether_msgs_py.description import Description
from tether_sim import cli
from tether_sim.core.frames import orbit_frame, to_frame
from tether_sim.core.metrics import SHAPE_METRICS, relative_motion
from tether_sim.postprocess.recording import read_recording
from wire_fixtures import CONTROL_DT, TETHERS, decoded_markers, describe, formation_snapshot, state_messages

BEADS = 2


def beaded_snapshot(step=7) -> tuple:
    """The fixtures' snapshot with two beads per tether at awkward float64 positions."""
    snap = formation_snapshot(step)
    rng = np.random.default_rng(3)
    beads = 6.778137e6 * rng.random((len(TETHERS), BEADS, 3)) + np.nextafter(1.0, 0.0)
    beads[0, 1, 2] = 5e-324
    beads.flags.writeable = False
    return dataclasses.replace(snap, bead_position=beads)


def test_beads_round_trip_exactly_for_followers_and_stay_off_the_controllers_snapshot():
    snap = beaded_snapshot()
    desc = describe(snap, controllers=('c1',))
    wire = cv.wire_for(desc.kind)
    assert desc.beads == BEADS and wire.shape_types(desc) == {topics.BEADS: JointState}
    assert topics.BEADS in wire.followed_types(desc) and topics.BEADS not in wire.snapshot_types(desc)
    msgs = state_messages(snap)
    beads = msgs[topics.BEADS]
    assert tuple(beads.name[:7]) == ('tether12/bead1/x', 'tether12/bead1/y', 'tether12/bead1/z',
                                     'tether12/bead2/x', 'tether12/bead2/y', 'tether12/bead2/z', 'tether23/bead1/x')
    assert (beads.header.frame_id, beads.header.stamp) == ('eci', msgs[topics.STATE].header.stamp)
    assert list(beads.velocity) == [] and list(beads.effort) == []
    got = received(msgs)
    assert set(got) == set(wire.state_types(desc))
    assert_same_snapshot(wire.snapshot_from_parts(desc, got), snap)   # a follower's: with the beads
    controller = wire.snapshot_from_parts(desc, {topics.STATE: got[topics.STATE]})
    assert controller.bead_position is None
    assert_same_snapshot(controller, dataclasses.replace(snap, bead_position=None))


def test_bead_joints_in_another_order_are_reordered():
    snap = beaded_snapshot()
    msgs = state_messages(snap)
    b = msgs[topics.BEADS]
    perm = list(reversed(range(len(b.name))))
    msgs[topics.BEADS] = JointState(header=b.header, name=[b.name[i] for i in perm],
                                    position=[b.position[i] for i in perm])
    assert_same_snapshot(cv.formation_snapshot(describe(snap), received(msgs)), snap)


def test_bead_bytes_are_what_rclpy_serializes():
    data = cv.formation_wire(beaded_snapshot(), views=False)[topics.BEADS]
    theirs = serialize_message(deserialize_message(data, JointState))
    assert 0 <= len(theirs) - len(data) <= 16
    assert all(data[i] == 0 for i, (a, b) in enumerate(zip(theirs, data)) if a != b)


def test_a_follower_completes_a_step_with_its_beads_a_controller_without():
    snap = beaded_snapshot()
    desc = describe(snap)
    got = received(state_messages(snap))
    follower, controller = SnapshotAssembler(desc, shape=True), SnapshotAssembler(desc)
    assert follower.add(topics.STATE, got[topics.STATE]) is None   # waits for the beads
    assert_same_snapshot(follower.add(topics.BEADS, got[topics.BEADS]), snap)
    assert controller.add(topics.STATE, got[topics.STATE]).bead_position is None


def test_without_beads_the_wire_and_the_description_are_unchanged():
    snap = formation_snapshot()
    desc = describe(snap)
    assert desc.beads == 0 and 'beads' not in json.loads(desc.to_msg().data)
    assert topics.BEADS not in cv.formation_wire(snap) and topics.BEADS not in cv.WIRES[desc.kind].state_types(desc)
    beaded = describe(beaded_snapshot(), CONTROL_DT, ('a',), scenario={'x': 0.1})
    assert json.loads(beaded.to_msg().data)['beads'] == BEADS
    assert Description.from_msg(beaded.to_msg()) == beaded


def test_markers_draw_each_beaded_tether_as_a_strip_through_its_beads_in_the_orbit_frame():
    snap = beaded_snapshot()
    bodies, *tethers = decoded_markers(snap)
    assert [m.type for m in tethers] == [Marker.LINE_STRIP] * len(TETHERS)
    assert [m.id for m in tethers] == [1, 2, 3] and {m.header.frame_id for m in tethers} == {'orbit'}
    r_com, v_com, _, _ = relative_motion(snap)
    c_ei = orbit_frame(r_com, v_com)
    for k, ((i, j), strip) in enumerate(zip(snap.tether_pairs, tethers)):
        xyz = np.array([(p.x, p.y, p.z) for p in strip.points])
        ends = np.array([(p.x, p.y, p.z) for p in (bodies.points[i], bodies.points[j])])
        np.testing.assert_array_equal(xyz[[0, -1]], ends)
        np.testing.assert_allclose(xyz[1:-1], to_frame(c_ei, snap.bead_position[k] - r_com), rtol=0, atol=1e-6)
    massless = decoded_markers(formation_snapshot())
    assert [m.type for m in massless] == [Marker.SPHERE_LIST, Marker.LINE_LIST]


def test_a_recording_of_a_lumped_run_gives_the_in_process_shape_metrics(run, tmp_path, capsys):
    result = run('lumped_tethers_lp40', 'duration=120')
    path = write_formation_recording(tmp_path / 'beads.mcap', result)
    rebuilt = read_recording(path).series
    np.testing.assert_array_equal(rebuilt.bead_position, result.series.bead_position)
    assert cli.main(['analyze', str(path), '--json']) == 0
    got = json.loads(capsys.readouterr().out)['metrics']
    expected = json.loads(json.dumps(result.metrics))
    assert got == expected and got['tether_bow_max_m'] > 0.0
    assert all(got[k] is not None for k in SHAPE_METRICS)
