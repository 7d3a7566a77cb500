"""Unit quaternions (x, y, z, w) and the rotation matrices they stand for, in plain floats.

A quaternion here is the rotation taking child (e.g. body) coordinates to parent (e.g.
inertial) coordinates, as tf2 and scipy order them. Written out rather than taken from scipy:
its import costs a node 0.3 s of CPU at start, and its from_matrix and numpy on one 3x3 cost
100+ us a call, where /tf and the scene convert one every views step.
"""
from __future__ import annotations

import math

import numpy as np


def quaternion(parent_from_child) -> tuple:
    """(x, y, z, w) of a rotation matrix (Shepperd's method, on the largest of w, x, y, z)."""
    (m00, m01, m02), (m10, m11, m12), (m20, m21, m22) = np.asarray(parent_from_child, dtype=float).tolist()
    trace = m00 + m11 + m22
    if trace > 0.0:
        s = 2.0 * math.sqrt(trace + 1.0)
        return ((m21 - m12) / s, (m02 - m20) / s, (m10 - m01) / s, 0.25 * s)
    if m00 > m11 and m00 > m22:
        s = 2.0 * math.sqrt(1.0 + m00 - m11 - m22)
        return (0.25 * s, (m01 + m10) / s, (m02 + m20) / s, (m21 - m12) / s)
    if m11 > m22:
        s = 2.0 * math.sqrt(1.0 + m11 - m00 - m22)
        return ((m01 + m10) / s, 0.25 * s, (m12 + m21) / s, (m02 - m20) / s)
    s = 2.0 * math.sqrt(1.0 + m22 - m00 - m11)
    return ((m02 + m20) / s, (m12 + m21) / s, 0.25 * s, (m10 - m01) / s)


def rotation_matrix(q) -> np.ndarray:
    """The rotation matrix of a quaternion (x, y, z, w), normalised first as tf2 does."""
    x, y, z, w = np.asarray(q, dtype=float) / np.linalg.norm(q)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
