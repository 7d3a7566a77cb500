"""The contract's hot messages written straight to CDR bytes, as ``Publisher.publish`` takes them.

Building an rclpy message object and converting it for publishing dominates a sender's cost
per step (measured here: 20 us per Odometry object against 10 us for its bytes, and the
sequence setters of JointState check every element in Python), so the simulator and the
controllers publish the bytes these encoders write. Each encoder follows its ``.msg``
definition field by field; tests check every one byte for byte against
``rclpy.serialization.serialize_message`` of the same message object.

Encoding: plain (XCDR1) little-endian CDR, the one ``tether_msgs_py.parts`` reads: the 4-byte
encapsulation header 0x00 0x01 0x00 0x00, then each field aligned to its size relative to the
end of that header; strings as uint32 length (with the NUL) + bytes + NUL; sequences as uint32
count + elements.
"""
from __future__ import annotations

import functools
import struct
from collections.abc import Sequence
from typing import NamedTuple

import numpy as np

from tether_sim.core.timebase import NS_PER_S

_ENCAPSULATION = b'\x00\x01\x00\x00'
_ZERO_COVARIANCE = bytes(36 * 8)   # float64[36] left zero: the simulator's states are exact
IDENTITY = (0.0, 0.0, 0.0, 1.0)
ZERO3 = (0.0, 0.0, 0.0)


class _Writer:
    """Sequential CDR writer; ``bytes()`` of it is the serialized message."""

    __slots__ = ('buf',)

    def __init__(self):
        self.buf = bytearray(_ENCAPSULATION)

    def _align(self, n: int) -> None:
        self.buf += bytes(-(len(self.buf) - 4) % n)

    def u32(self, v: int) -> None:
        self._align(4)
        self.buf += struct.pack('<I', v)

    def stamp(self, ns: int) -> None:
        self._align(4)
        sec, nanosec = divmod(ns, NS_PER_S)
        self.buf += struct.pack('<iI', sec, nanosec)

    def string(self, s: str) -> None:
        data = s.encode()
        self.u32(len(data) + 1)
        self.buf += data + b'\x00'

    def i32s(self, *values: int) -> None:
        self._align(4)
        self.buf += struct.pack(f'<{len(values)}i', *values)

    def floats(self, values) -> None:
        self._align(4)
        self.buf += struct.pack(f'<{len(values)}f', *values)

    def doubles(self, values) -> None:
        self._align(8)
        self.buf += struct.pack(f'<{len(values)}d', *values)

    def raw_doubles(self, data: bytes) -> None:
        """Already packed float64s (e.g. a zero covariance)."""
        self._align(8)
        self.buf += data

    def double_seq(self, values) -> None:
        self.u32(len(values))
        if len(values):
            self.raw_doubles(np.asarray(values, dtype='<f8').tobytes())

    def header(self, ns: int, frame_id: str) -> None:
        self.stamp(ns)
        self.string(frame_id)

    def __bytes__(self) -> bytes:
        return bytes(self.buf)


def odometry(ns: int, frame_id: str, child_frame_id: str, position, velocity,
             quaternion=IDENTITY, omega=ZERO3) -> bytes:
    """nav_msgs/Odometry: header, child_frame_id, pose (position, orientation, covariance),
    twist (linear, angular, covariance); covariances zero."""
    w = _Writer()
    w.header(ns, frame_id)
    w.string(child_frame_id)
    w.doubles((*position, *quaternion))
    w.raw_doubles(_ZERO_COVARIANCE)
    w.doubles((*velocity, *omega))
    w.raw_doubles(_ZERO_COVARIANCE)
    return bytes(w)


@functools.lru_cache(maxsize=256)
def _after_stamp(frame_id: str, names: tuple[str, ...]) -> bytes:
    """A JointState's frame_id and names, as they follow its stamp: the same every step."""
    w = _Writer()
    w.header(0, frame_id)
    w.u32(len(names))
    for name in names:
        w.string(name)
    return bytes(w.buf[12:])   # after the encapsulation header and the stamp


def joint_state(ns: int, frame_id: str, names: Sequence[str], position=(), velocity=(), effort=()) -> bytes:
    """sensor_msgs/JointState: header, name[], position[], velocity[], effort[]."""
    w = _Writer()
    w.stamp(ns)
    w.buf += _after_stamp(frame_id, tuple(names))
    w.double_seq(position)
    w.double_seq(velocity)
    w.double_seq(effort)
    return bytes(w)


def wrench_stamped(ns: int, frame_id: str, force=ZERO3, torque=ZERO3) -> bytes:
    """geometry_msgs/WrenchStamped: header, wrench (force, torque)."""
    w = _Writer()
    w.header(ns, frame_id)
    w.doubles((*force, *torque))
    return bytes(w)


def vector3_stamped(ns: int, frame_id: str, vector) -> bytes:
    """geometry_msgs/Vector3Stamped: header, vector."""
    w = _Writer()
    w.header(ns, frame_id)
    w.doubles(tuple(vector))
    return bytes(w)


def clock(ns: int) -> bytes:
    """rosgraph_msgs/Clock: clock (builtin_interfaces/Time)."""
    w = _Writer()
    w.stamp(ns)
    return bytes(w)


def tf_message(ns: int, transforms) -> bytes:
    """tf2_msgs/TFMessage: transforms[] of geometry_msgs/TransformStamped (header,
    child_frame_id, transform (translation, rotation)); ``transforms`` as
    ``tether_msgs_py.transforms.Transform``, all stamped ``ns``."""
    w = _Writer()
    w.u32(len(transforms))
    for t in transforms:
        w.header(ns, t.parent)
        w.string(t.child)
        w.doubles((*t.translation, *t.rotation))
    return bytes(w)


class Marker(NamedTuple):
    """The visualization_msgs/Marker fields a 3-D view sets; the rest are left at their
    defaults (pose the identity, no lifetime, texture, text or mesh). ``points`` (N, 3) m,
    ``colors`` (r, g, b, a) per point or empty, ``color`` the marker's own."""
    ns: str
    id: int
    type: int
    scale: tuple
    color: tuple
    points: np.ndarray
    colors: Sequence[tuple] = ()


# A Marker's fields from pose on that a view leaves at their defaults: pose = identity
_IDENTITY_POSE = struct.pack('<7d', 0.0, 0.0, 0.0, *IDENTITY)


def marker_array(stamp_ns: int, frame_id: str, markers: Sequence[Marker]) -> bytes:
    """visualization_msgs/MarkerArray of ``markers``, each with header (stamp_ns, frame_id) and
    action ADD (0). Field order as in Marker.msg (ROS 2 Jazzy on): header, ns, id, type,
    action, pose, scale, color, lifetime, frame_locked, points[], colors[], texture_resource,
    texture (sensor_msgs/CompressedImage), uv_coordinates[], text, mesh_resource, mesh_file
    (visualization_msgs/MeshFile), mesh_use_embedded_materials."""
    w = _Writer()
    w.u32(len(markers))
    for m in markers:
        w.header(stamp_ns, frame_id)
        w.string(m.ns)
        w.i32s(m.id, m.type, 0)
        w.raw_doubles(_IDENTITY_POSE)
        w.doubles(tuple(m.scale))
        w.floats(tuple(m.color))
        w.i32s(0, 0)                 # lifetime
        w.buf += b'\x00'              # frame_locked
        points = np.asarray(m.points, dtype='<f8').reshape(-1, 3)
        w.u32(len(points))
        if len(points):
            w.raw_doubles(points.tobytes())
        w.u32(len(m.colors))
        if len(m.colors):
            w.floats([c for color in m.colors for c in color])
        w.buf += _MARKER_TAIL        # after colors[]: 4-aligned, so its padding never changes
    return bytes(w)


def _marker_tail() -> bytes:
    """texture_resource, texture (header, format, data[]), uv_coordinates[], text,
    mesh_resource, mesh_file (filename, data[]), mesh_use_embedded_materials: all empty."""
    w = _Writer()
    w.string('')
    w.header(0, '')
    w.string('')
    w.u32(0)
    w.u32(0)
    w.string('')
    w.string('')
    w.string('')
    w.u32(0)
    w.buf += b'\x00'
    return bytes(w.buf[len(_ENCAPSULATION):])


_MARKER_TAIL = _marker_tail()
