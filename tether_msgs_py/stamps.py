"""Sim time on the wire: integer nanoseconds in ``header.stamp``.

A stamp is the identity of a simulation step: every message of step k carries the same stamp,
t_k in ns. Core times are floats; they cross the wire exactly when they are ns-quantized, i.e.
``t == ns / 1e9`` for an integer ns, which ``step_time`` guarantees.
"""
from __future__ import annotations

from builtin_interfaces.msg import Time

from tether_sim.core.timebase import NS_PER_S, ns_to_seconds, seconds_to_ns, step_time  # noqa: F401


def step_of(ns: int, control_dt: float) -> int:
    """Step index of a stamp (inverse of ``step_time``)."""
    return round(ns / seconds_to_ns(control_dt))


def to_stamp(t: float) -> Time:
    sec, nanosec = divmod(seconds_to_ns(t), NS_PER_S)
    return Time(sec=sec, nanosec=nanosec)


def stamp_ns(stamp: Time) -> int:
    return stamp.sec * NS_PER_S + stamp.nanosec


def stamp_seconds(stamp: Time) -> float:
    return ns_to_seconds(stamp_ns(stamp))

