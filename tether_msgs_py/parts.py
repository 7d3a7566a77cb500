"""The fields a receiver uses, read from a message object or straight from its CDR bytes.

Deserializing into rclpy message objects dominates a receiver's cost per step (measured here:
46 us per Odometry, 41 us per WrenchStamped, mostly building nested Python objects), so hot
subscriptions take raw bytes and ``decode`` reads only what the conversions need (a few us).
Both paths produce the same parts, and ``conversions`` builds snapshots and commands from parts
only, so there is one assembly code path; tests check the two readers agree field for field.

CDR here is the plain (XCDR1) little-endian encoding every ROS 2 RMW on x86 and ARM writes: a
4-byte encapsulation header (0x00 0x01), then fields aligned to their size relative to the end
of that header. Anything else is refused rather than misread: ``decode`` raises
``MalformedMessage`` (a ValueError) for bytes that are not a message of the type.
"""
from __future__ import annotations

import struct
from typing import NamedTuple

import numpy as np
from geometry_msgs.msg import Vector3Stamped, WrenchStamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import JointState

from tether_msgs_py.stamps import stamp_ns


class MalformedMessage(ValueError):
    """Bytes that do not decode as the expected message type (wrong encoding, cut, garbage)."""


class OdometryPart(NamedTuple):
    ns: int
    position: tuple     # (x, y, z)
    orientation: tuple  # (x, y, z, w)
    linear: tuple       # twist.linear
    angular: tuple      # twist.angular


class JointPart(NamedTuple):
    ns: int
    name: tuple
    position: np.ndarray
    velocity: np.ndarray
    effort: np.ndarray


class WrenchPart(NamedTuple):
    ns: int
    force: tuple
    torque: tuple


class Vector3Part(NamedTuple):
    ns: int
    vector: tuple


def _xyz(v):
    return (v.x, v.y, v.z)


def of_message(msg):
    """Part of a deserialized message object."""
    ns = stamp_ns(msg.header.stamp)
    if isinstance(msg, Odometry):
        q = msg.pose.pose.orientation
        return OdometryPart(ns, _xyz(msg.pose.pose.position), (q.x, q.y, q.z, q.w),
                            _xyz(msg.twist.twist.linear), _xyz(msg.twist.twist.angular))
    if isinstance(msg, JointState):
        return JointPart(ns, tuple(msg.name), np.array(msg.position, dtype=float),
                         np.array(msg.velocity, dtype=float), np.array(msg.effort, dtype=float))
    if isinstance(msg, WrenchStamped):
        return WrenchPart(ns, _xyz(msg.wrench.force), _xyz(msg.wrench.torque))
    if isinstance(msg, Vector3Stamped):
        return Vector3Part(ns, _xyz(msg.vector))
    raise TypeError(f'no part for {type(msg).__name__}')


# Serialized name sequences already parsed -> their names, oldest first (a few per process:
# the state a follower reads, the commands the simulator takes).
_NAME_BLOCKS: dict[bytes, tuple] = {}
_NAME_BLOCKS_KEPT = 8


class _Reader:
    """Sequential CDR reader over one serialized message."""

    __slots__ = ('buf', 'pos')

    def __init__(self, buf: bytes):
        if len(buf) < 4 or buf[0] != 0 or buf[1] != 1:
            raise ValueError('not a plain little-endian CDR message (encapsulation 0x0001)')
        self.buf, self.pos = buf, 4

    def _align(self, n: int) -> None:
        self.pos += -(self.pos - 4) % n

    def u32(self) -> int:
        self._align(4)
        (v,) = struct.unpack_from('<I', self.buf, self.pos)
        self.pos += 4
        return v

    def stamp_ns(self) -> int:
        self._align(4)
        sec, nanosec = struct.unpack_from('<iI', self.buf, self.pos)
        self.pos += 8
        return sec * 1_000_000_000 + nanosec

    def string(self) -> str:
        n = self.u32()
        s = self.buf[self.pos:self.pos + n - 1].decode()
        self.pos += n
        return s

    def names(self) -> tuple:
        """A string sequence. A sender repeats the same joint names every step, so the blocks
        seen last are recognised byte for byte instead of parsed again (the count and every
        length are inside the block, so a match reads exactly what parsing would)."""
        self._align(4)
        start = self.pos
        for block, names in _NAME_BLOCKS.items():
            if self.buf.startswith(block, start):
                self.pos = start + len(block)
                return names
        names = tuple(self.string() for _ in range(self.u32()))
        if len(_NAME_BLOCKS) >= _NAME_BLOCKS_KEPT:
            del _NAME_BLOCKS[next(iter(_NAME_BLOCKS))]
        _NAME_BLOCKS[bytes(self.buf[start:self.pos])] = names
        return names

    def doubles(self, n: int) -> tuple:
        self._align(8)
        v = struct.unpack_from(f'<{n}d', self.buf, self.pos)
        self.pos += 8 * n
        return v

    def double_seq(self) -> np.ndarray:
        n = self.u32()
        if n == 0:
            return np.zeros(0)
        self._align(8)
        v = np.frombuffer(self.buf, dtype='<f8', count=n, offset=self.pos).copy()
        self.pos += 8 * n
        return v

    def header_ns(self) -> int:
        ns = self.stamp_ns()
        self.string()   # frame_id: fixed by the contract per topic
        return ns


def _odometry(r: _Reader) -> OdometryPart:
    ns = r.header_ns()
    r.string()                          # child_frame_id
    pose = r.doubles(7)
    r.doubles(36)                       # pose covariance
    twist = r.doubles(6)
    return OdometryPart(ns, pose[:3], pose[3:7], twist[:3], twist[3:])


def _joint_state(r: _Reader) -> JointPart:
    ns = r.header_ns()
    return JointPart(ns, r.names(), r.double_seq(), r.double_seq(), r.double_seq())


def _wrench(r: _Reader) -> WrenchPart:
    ns = r.header_ns()
    w = r.doubles(6)
    return WrenchPart(ns, w[:3], w[3:])


def _vector3(r: _Reader) -> Vector3Part:
    return Vector3Part(r.header_ns(), r.doubles(3))


_DECODERS = {Odometry: _odometry, JointState: _joint_state, WrenchStamped: _wrench,
             Vector3Stamped: _vector3}


def decode(msg_type, data: bytes):
    """Part of a serialized message of ``msg_type`` (as a raw subscription delivers it)."""
    try:
        return _DECODERS[msg_type](_Reader(data))
    except (ValueError, struct.error, UnicodeDecodeError) as err:
        raise MalformedMessage(f'{len(data)} bytes that are not a {msg_type.__name__}: {err}') from err


def decodable(msg_type) -> bool:
    return msg_type in _DECODERS
