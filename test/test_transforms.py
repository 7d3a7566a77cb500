"""The run's frames as tf2 transforms (tether_msgs_py.transforms): composing eci -> orbit ->
strobo gives back the strobo-frame positions the core computes (eqs 5.67-5.68), the encoded
TFMessage is what rclpy reads, and markers sit in the orbit frame around the origin."""
import numpy as np
import pytest
from rclpy.serialization import deserialize_message, serialize_message
from scipy.spatial.transform import Rotation
from tf2_msgs.msg import TFMessage

from tether_sim.core.frames import orbit_frame
from tether_sim.core.metrics import orbit_and_strobo, relative_motion
from tether_sim.core.simulation import FormationSimulation
from tether_sim.scenario import load_scenario
from tether_sim.scenario.build import build_formation
from tether_msgs_py import cdr, topics
from tether_msgs_py.description import Description
from wire_fixtures import decoded_markers
from tether_msgs_py.transforms import cone_angle, dynamic_transforms, matrix, orbit_axes, static_transforms
from tether_sim.core.quaternions import quaternion
from wire_fixtures import rigid_snapshot


def advanced(preset: str, steps: int, *overrides: str):
    scenario = load_scenario(preset, list(overrides))
    sim = FormationSimulation(build_formation(scenario))
    for _ in range(steps):
        sim.apply({})
        sim.advance()
    return sim, Description.of_formation(sim.snapshot(), sim.control_dt, (), scenario.data)


def strobo_from_tf(dynamic, static, child: str) -> np.ndarray:
    """The origin of frame ``child`` in strobo coordinates: (eci->orbit . orbit->strobo)^-1 . eci->child."""
    by_child = {t.child: t for t in (*dynamic, *static)}
    eci_from_strobo = matrix(by_child[topics.FRAME_ORBIT]) @ matrix(by_child[topics.FRAME_STROBO])
    return (np.linalg.inv(eci_from_strobo) @ matrix(by_child[child]))[:3, 3]


@pytest.mark.parametrize('preset, beta_deg, steps', [('tethers_lp40', 40.0, 30), ('tethers_lp40', 17.5, 5),
                                                     ('ring6_lp40', 63.0, 12), ('has4_lp40', 40.0, 1)])
def test_composed_frames_give_the_core_strobo_positions(preset, beta_deg, steps):
    sim, desc = advanced(preset, steps, f'initial_conditions.cone_angle_deg={beta_deg}', 'perturbations.j2=true')
    snap = sim.snapshot()
    assert cone_angle(desc) == pytest.approx(np.radians(beta_deg), abs=0.0)
    _, _, r_s = orbit_and_strobo(snap, cone_angle(desc))
    dynamic, static = dynamic_transforms('formation', snap), static_transforms(cone_angle(desc))
    for i, body in enumerate(snap.body_names):
        np.testing.assert_allclose(strobo_from_tf(dynamic, static, body), r_s[i], rtol=0, atol=1e-6)
    # the strobo frame: the orbit frame turned by -beta_o about e2, so s3 leans from e3 by beta_o
    s3_in_orbit = matrix(static[0])[:3, 2]
    assert np.degrees(np.arccos(s3_in_orbit[2])) == pytest.approx(beta_deg, abs=1e-9)


def test_orbit_frame_axes_are_anti_nadir_in_track_and_normal():
    sim, _ = advanced('tethers_lp40', 3)
    snap = sim.snapshot()
    r_com, v_com, _, _ = relative_motion(snap)
    orbit = dynamic_transforms('formation', snap)[0]
    assert (orbit.parent, orbit.child) == (topics.FRAME_ECI, topics.FRAME_ORBIT)
    axes = matrix(orbit)[:3, :3]   # columns: e1, e2, e3 in eci
    np.testing.assert_allclose(orbit.translation, r_com, rtol=0, atol=0)
    np.testing.assert_allclose(axes[:, 0], r_com / np.linalg.norm(r_com), atol=1e-15)
    h = np.cross(r_com, v_com)
    np.testing.assert_allclose(axes[:, 2], h / np.linalg.norm(h), atol=1e-15)
    np.testing.assert_allclose(axes, orbit_frame(r_com, v_com).T, atol=1e-15)


def test_rigid_body_frame_is_its_attitude():
    snap = rigid_snapshot()
    body = dynamic_transforms('rigid_body', snap)[1]
    assert (body.parent, body.child) == (topics.FRAME_ECI, topics.FRAME_RIGID_BODY)
    assert body.rotation == tuple(snap.quaternion_ib) and body.translation == tuple(snap.position)
    desc = Description.of_rigid_body(snap, 0.1, (), {'rigid_body': {'cone_angle_deg': 45.0}})
    assert cone_angle(desc) == pytest.approx(np.pi / 4)
    assert cone_angle(Description.of_rigid_body(snap, 0.1)) is None


def test_tf_message_bytes_read_back_with_rclpy():
    sim, _ = advanced('ring6_lp40', 2)
    snap = sim.snapshot()
    transforms = dynamic_transforms('formation', snap)
    ns = 123_456_789_012
    msg = deserialize_message(cdr.tf_message(ns, transforms), TFMessage)
    assert len(msg.transforms) == 1 + len(snap.body_names)
    for t, m in zip(transforms, msg.transforms):
        assert (m.header.frame_id, m.child_frame_id) == (t.parent, t.child)
        assert m.header.stamp.sec * 10 ** 9 + m.header.stamp.nanosec == ns
        tr, q = m.transform.translation, m.transform.rotation
        assert (tr.x, tr.y, tr.z) == t.translation and (q.x, q.y, q.z, q.w) == t.rotation
    assert deserialize_message(serialize_message(msg), TFMessage) == msg
    assert deserialize_message(cdr.tf_message(0, []), TFMessage).transforms == []


def test_orbit_axes_are_the_core_orbit_frame_and_quaternions_cover_every_branch():
    sim, _ = advanced('ring6_lp40', 2, 'perturbations.j2=true')
    r_com, v_com, _, _ = relative_motion(sim.snapshot())
    np.testing.assert_allclose(np.array(orbit_axes(r_com, v_com)), orbit_frame(r_com, v_com), rtol=0, atol=1e-15)
    rotations = Rotation.random(200, random_state=3)
    rotations = [*rotations, Rotation.from_rotvec([np.pi, 0, 0]), Rotation.from_rotvec([0, np.pi, 0]),
                 Rotation.from_rotvec([0, 0, np.pi]), Rotation.identity()]   # trace <= 0: the other branches
    for r in rotations:
        np.testing.assert_allclose(Rotation.from_quat(quaternion(r.as_matrix())).as_matrix(), r.as_matrix(),
                                   rtol=0, atol=1e-15)


def test_quaternions_are_unit_and_match_their_matrices():
    sim, desc = advanced('tethers_lp40', 4)
    for t in (*dynamic_transforms('formation', sim.snapshot()), *static_transforms(cone_angle(desc))):
        assert np.linalg.norm(t.rotation) == pytest.approx(1.0, abs=1e-15)
        np.testing.assert_allclose(Rotation.from_quat(t.rotation).as_matrix(), matrix(t)[:3, :3], rtol=0, atol=1e-15)


def test_markers_are_in_the_orbit_frame_around_the_origin():
    sim, _ = advanced('tethers_lp40', 3)
    snap = sim.snapshot()
    bodies = decoded_markers(snap)[0]
    assert bodies.header.frame_id == topics.FRAME_ORBIT
    points = np.array([[p.x, p.y, p.z] for p in bodies.points])
    r_e, _, _ = orbit_and_strobo(snap, 0.0)
    np.testing.assert_allclose(points, r_e, rtol=0, atol=0)
    assert np.linalg.norm(points, axis=1).max() < 2 * snap.tether_length.max()   # km scale, not 7,000 km
