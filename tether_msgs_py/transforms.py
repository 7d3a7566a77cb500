"""The frames of a run as tf2 transforms: eci -> orbit -> strobo, and each body's own frame.

A transform parent -> child is the pose of the child frame in the parent frame, as tf2 has
it: ``translation`` is the child's origin in parent coordinates (m), ``rotation`` the
quaternion (x, y, z, w) turning child coordinates into parent coordinates.

* ``eci -> orbit``: the e frame of eq 5.67 (e1 anti-nadir, e2 in-track, e3 orbit normal),
  origin at the formation's centre of mass (eqs 5.83-5.84), rotating with nu. Built from the
  CoM's R and V (``orbit_axes``, the one-state form of ``core.frames.orbit_frame``), so it
  stays right when J2 or thrust tilts the orbit plane.
* ``orbit -> strobo``: the s frame of eq 5.68, C^si = R_2(-beta_o) R_3(nu), i.e. the orbit
  frame turned by the constant -beta_o about e2 (beta_o: the initial cone angle, theta_0 of a
  rigid body); origin the CoM. Constant, hence /tf_static.
* ``eci -> <body>`` for each satellite: its position, identity rotation (a point mass has
  no attitude, docs/interfaces.md); ``eci -> rigid_body``: CoM and attitude of the rigid body.

Pure (numpy; no scipy, whose import would add 0.3 s to every simulator and viewer start): the
simulator publishes these, the viewer and the tests compute them.
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from tether_sim.core.frames import strobo_from_orbit
from tether_sim.core.quaternions import quaternion, rotation_matrix
from tether_sim.core.metrics import relative_motion
from tether_msgs_py.description import FORMATION, RIGID_BODY, Description
from tether_msgs_py.topics import FRAME_ECI, FRAME_ORBIT, FRAME_RIGID_BODY, FRAME_STROBO

IDENTITY = (0.0, 0.0, 0.0, 1.0)
ORIGIN = (0.0, 0.0, 0.0)


class Transform(NamedTuple):
    parent: str
    child: str
    translation: tuple   # (3,) m, child origin in parent coordinates
    rotation: tuple      # (x, y, z, w), child -> parent


def cone_angle(description: Description) -> float | None:
    """beta_o of eq 5.68 (rad), from the run's resolved scenario (None if it names none)."""
    section = 'initial_conditions' if description.kind == FORMATION else 'rigid_body'
    deg = description.scenario.get(section, {}).get('cone_angle_deg')
    return None if deg is None else math.radians(deg)


def orbit_axes(r_com, v_com) -> tuple:
    """e1, e2, e3 of eq 5.67 for one CoM state, as ``core.frames.orbit_frame`` builds them
    (rows of C^ei), in plain floats: numpy's cross and norm on 3-vectors cost ~50x more."""
    rx, ry, rz = (float(x) for x in r_com)
    vx, vy, vz = (float(x) for x in v_com)
    n = math.sqrt(rx * rx + ry * ry + rz * rz)
    e1 = (rx / n, ry / n, rz / n)
    hx, hy, hz = ry * vz - rz * vy, rz * vx - rx * vz, rx * vy - ry * vx
    n = math.sqrt(hx * hx + hy * hy + hz * hz)
    e3 = (hx / n, hy / n, hz / n)
    e2 = (e3[1] * e1[2] - e3[2] * e1[1], e3[2] * e1[0] - e3[0] * e1[2], e3[0] * e1[1] - e3[1] * e1[0])
    return e1, e2, e3


def static_transforms(beta0: float) -> list[Transform]:
    """What goes on /tf_static: orbit -> strobo (v_e = C^se^T v_s)."""
    return [Transform(FRAME_ORBIT, FRAME_STROBO, ORIGIN, quaternion(strobo_from_orbit(beta0).T))]


def _orbit(r_com, v_com) -> Transform:
    """eci -> orbit: v_i = C^ei^T v_e, origin the CoM."""
    return Transform(FRAME_ECI, FRAME_ORBIT, tuple(float(x) for x in r_com),
                     quaternion(np.transpose(orbit_axes(r_com, v_com))))


def formation_transforms(snap) -> list[Transform]:
    """A formation's /tf of a step: eci -> orbit, eci -> each body (identity: no attitude)."""
    r_com, v_com, _, _ = relative_motion(snap)
    return [_orbit(r_com, v_com), *(Transform(FRAME_ECI, name, tuple(float(x) for x in r), IDENTITY)
                                    for name, r in zip(snap.body_names, snap.position))]


def rigid_body_transforms(snap) -> list[Transform]:
    """A rigid body's /tf of a step: eci -> orbit (its CoM), eci -> rigid_body (attitude q_ib)."""
    return [_orbit(snap.position, snap.velocity),
            Transform(FRAME_ECI, FRAME_RIGID_BODY, tuple(float(x) for x in snap.position),
                      tuple(float(q) for q in snap.quaternion_ib))]


DYNAMIC = {FORMATION: formation_transforms, RIGID_BODY: rigid_body_transforms}


def dynamic_transforms(kind: str, snap) -> list[Transform]:
    """What goes on /tf each step, for a model of ``kind`` (``Description.kind``)."""
    return DYNAMIC[kind](snap)


def matrix(transform: Transform) -> np.ndarray:
    """4x4 homogeneous parent-from-child matrix of a transform."""
    m = np.eye(4)
    m[:3, :3] = rotation_matrix(transform.rotation)
    m[:3, 3] = transform.translation
    return m
