"""The ready-made 3-D scene of a step (foxglove.SceneUpdate), in the stroboscopic frame.

Everything is drawn in ``strobo`` (eq 5.68, origin the CoM), where a formation in strobo-planar
motion is a still ring in the s1-s2 plane; positions are the core's (``orbit_and_strobo``), so a
panel shows exactly what the metrics measure. Formation: bodies as spheres with their names,
tethers as lines, green taut and orange slack (per-vertex colours), the local angular momentum
h (eq 5.65) as an arrow from the CoM, and the strobo plane as a translucent disc; sizes scale
with the longest tether. A lumped-mass tether is drawn through its beads (a follower's
snapshot carries them, from ``/formation/beads``). Rigid body: its body axes as unit arrows
(1 m: the model has no size), H as an arrow, and the plane. ``formation_plot`` is the
per-step numbers the shipped layout plots (docs/live_view.md).
"""
from __future__ import annotations

import math

import numpy as np
from foxglove.messages import (ArrowPrimitive, Color, CylinderPrimitive, KeyValuePair, LinePrimitive,
                               LinePrimitiveLineType, Point3, Pose, Quaternion, SceneEntity, SceneUpdate,
                               SpherePrimitive, TextPrimitive, Timestamp, Vector3)

from tether_sim.core.frames import orbit_frame, strobo_from_orbit
from tether_sim.core.metrics import orbit_and_strobo, tether_points
from tether_sim.core.quaternions import rotation_matrix
from tether_sim.core.snapshot import FormationSnapshot, RigidBodySnapshot
from tether_sim.core.timebase import NS_PER_S, seconds_to_ns
from tether_msgs_py import markers
from tether_msgs_py.topics import FRAME_STROBO
from tether_msgs_py.description import FORMATION, RIGID_BODY

TAUT, SLACK, BODY = (Color(r=r, g=g, b=b, a=a) for r, g, b, a in (markers.TAUT, markers.SLACK, markers.BODY))
MOMENTUM = Color(r=0.9, g=0.2, b=0.9, a=1.0)
PLANE = Color(r=0.6, g=0.7, b=0.9, a=0.15)
AXES = (Color(r=1.0, g=0.2, b=0.2, a=1.0), Color(r=0.2, g=1.0, b=0.2, a=1.0), Color(r=0.2, g=0.4, b=1.0, a=1.0))
RIGID_AXIS_M = 1.0


def strobo_state(snap: FormationSnapshot, beta0: float) -> tuple[np.ndarray, np.ndarray]:
    """Body positions (N, 3) and local angular momentum h (3,) in the strobo frame."""
    _, h_e, r_s = orbit_and_strobo(snap, beta0)
    return r_s, strobo_from_orbit(beta0) @ h_e


def _vec(v) -> Vector3:
    return Vector3(x=float(v[0]), y=float(v[1]), z=float(v[2]))


def _pose(position=(0.0, 0.0, 0.0), q=(0.0, 0.0, 0.0, 1.0)) -> Pose:
    return Pose(position=_vec(position), orientation=Quaternion(x=float(q[0]), y=float(q[1]),
                                                                z=float(q[2]), w=float(q[3])))


def _x_towards(u: np.ndarray) -> tuple:
    """Quaternion turning +x onto direction u (an arrow primitive points along its +x)."""
    n = np.linalg.norm(u)
    if n == 0.0:
        return (0.0, 0.0, 0.0, 1.0)
    u = u / n
    axis = np.cross((1.0, 0.0, 0.0), u)
    s, c = np.linalg.norm(axis), u[0]
    if s < 1e-12:
        return (0.0, 0.0, 0.0, 1.0) if c > 0 else (0.0, 0.0, 1.0, 0.0)
    half = 0.5 * math.atan2(s, c)   # about axis / s by the angle between +x and u
    return (*(axis / s * math.sin(half)).tolist(), math.cos(half))


def _arrow(direction, length: float, color: Color) -> ArrowPrimitive:
    return ArrowPrimitive(pose=_pose(q=_x_towards(np.asarray(direction, dtype=float))), shaft_length=0.8 * length,
                          shaft_diameter=0.02 * length, head_length=0.2 * length, head_diameter=0.06 * length,
                          color=color)


def _plane(radius: float) -> CylinderPrimitive:
    """The s1-s2 plane as a thin disc (a cylinder's axis is its z)."""
    return CylinderPrimitive(pose=_pose(), size=Vector3(x=2 * radius, y=2 * radius, z=1e-3 * radius),
                             bottom_scale=1.0, top_scale=1.0, color=PLANE)


def _entity(stamp: Timestamp, name: str, **primitives) -> SceneEntity:
    return SceneEntity(timestamp=stamp, frame_id=FRAME_STROBO, id=name, frame_locked=True, **primitives)


def formation_scene(snap: FormationSnapshot, beta0: float) -> SceneUpdate:
    r_s, h_s = strobo_state(snap, beta0)
    stamp = Timestamp(*divmod(seconds_to_ns(snap.t), NS_PER_S))
    span = float(np.max(snap.tether_length)) if len(snap.tether_length) else max(float(np.abs(r_s).max()), 1.0)
    size = 0.03 * span
    spheres = [SpherePrimitive(pose=_pose(r), size=Vector3(x=size, y=size, z=size), color=BODY) for r in r_s]
    labels = [TextPrimitive(pose=_pose(r + (0.0, 0.0, 1.5 * size)), billboard=True, font_size=14.0,
                            scale_invariant=True, color=BODY, text=name) for name, r in zip(snap.body_names, r_s)]
    h = float(np.linalg.norm(h_s))
    return SceneUpdate(entities=[
        _entity(stamp, 'bodies', spheres=spheres, texts=labels,
                metadata=[KeyValuePair(key='step', value=str(snap.step))]),
        _entity(stamp, 'tethers', lines=_tether_lines(snap, beta0, 0.005 * span)),
        _entity(stamp, 'angular_momentum', arrows=[_arrow(h_s, 0.6 * span, MOMENTUM)] if h > 0 else [],
                metadata=[KeyValuePair(key='h_kg_m2_s', value=repr(h))]),
        _entity(stamp, 'strobo_plane', cylinders=[_plane(1.2 * max(float(np.linalg.norm(r_s, axis=1).max()), size))]),
    ])


def _tether_lines(snap: FormationSnapshot, beta0: float, thickness: float) -> list[LinePrimitive]:
    """Massless tethers: one line list, two vertices per tether. Lumped-mass tethers: a line
    strip per tether from its first body through its beads to its second (beads + 2 points)."""
    lines = [[Point3(x=float(x), y=float(y), z=float(z)) for x, y, z in tether]
             for tether in tether_points(snap, beta0)]
    colors = [SLACK if slack else TAUT for slack in snap.tether_slack]
    if snap.bead_position is not None:
        return [LinePrimitive(type=LinePrimitiveLineType.LineStrip, pose=_pose(), thickness=thickness,
                              points=points, color=color) for points, color in zip(lines, colors)]
    if not lines:
        return []
    return [LinePrimitive(type=LinePrimitiveLineType.LineList, pose=_pose(), thickness=thickness,
                          points=[p for points in lines for p in points],
                          colors=[c for c in colors for _ in range(2)])]


def rigid_body_scene(snap: RigidBodySnapshot, beta0: float) -> SceneUpdate:
    """Body axes and H of a rigid body, in strobo coordinates (C^si = C^se C^ei)."""
    c_si = strobo_from_orbit(beta0) @ orbit_frame(snap.position, snap.velocity)
    axes = c_si @ rotation_matrix(snap.quaternion_ib)   # columns: body axes in strobo
    stamp = Timestamp(*divmod(seconds_to_ns(snap.t), NS_PER_S))
    h_s = c_si @ np.asarray(snap.angular_momentum)
    return SceneUpdate(entities=[
        _entity(stamp, 'body_axes', arrows=[_arrow(axes[:, k], RIGID_AXIS_M, AXES[k]) for k in range(3)]),
        _entity(stamp, 'angular_momentum', arrows=[_arrow(h_s, 1.5 * RIGID_AXIS_M, MOMENTUM)],
                metadata=[KeyValuePair(key='h_kg_m2_s', value=repr(float(np.linalg.norm(h_s))))]),
        _entity(stamp, 'strobo_plane', cylinders=[_plane(1.5 * RIGID_AXIS_M)]),
    ])


SCENES = {FORMATION: formation_scene, RIGID_BODY: rigid_body_scene}   # by Description.kind


def formation_plot(snap: FormationSnapshot, beta0: float) -> dict:
    """One step's numbers for plots (JSON): tether lengths and each body's strobo out-of-plane
    distance s3 (the per-step quantity behind strobo_out_of_plane_max_m), by index and name."""
    r_s, _ = strobo_state(snap, beta0)
    return {'t': float(snap.t), 'step': int(snap.step),
            'tether_names': list(snap.tether_names), 'tether_length_m': [float(x) for x in snap.tether_length],
            'tether_slack': [bool(x) for x in snap.tether_slack],
            'body_names': list(snap.body_names), 'strobo_out_of_plane_m': [float(z) for z in r_s[:, 2]]}


PLOTS = {FORMATION: formation_plot}   # by Description.kind: what the shipped layout plots

PLOT_SCHEMA = {
    'type': 'object', 'title': 'tether_testbed formation plot values',
    'properties': {
        't': {'type': 'number', 'description': 'sim time, s'},
        'step': {'type': 'integer'},
        'tether_names': {'type': 'array', 'items': {'type': 'string'}},
        'tether_length_m': {'type': 'array', 'items': {'type': 'number'}, 'description': 'rho_ij, m'},
        'tether_slack': {'type': 'array', 'items': {'type': 'boolean'}},
        'body_names': {'type': 'array', 'items': {'type': 'string'}},
        'strobo_out_of_plane_m': {'type': 'array', 'items': {'type': 'number'},
                                  'description': 's3 of each body in the strobo frame, m'},
    },
}
