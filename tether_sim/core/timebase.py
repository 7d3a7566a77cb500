"""Sim time as whole nanoseconds, so that it crosses ROS stamps (integer ns) unchanged.

t_k = k * dt_ns / 1e9 exactly; a float ``k * 0.1`` would arrive rounded by up to 1 ns and an
in-process run and a lockstep node run would no longer agree bit for bit.
"""
NS_PER_S = 1_000_000_000


def seconds_to_ns(t: float) -> int:
    """Nearest integer nanosecond (exact inverse of ``ns_to_seconds`` for |ns| < 2**53)."""
    return round(t * NS_PER_S)


def ns_to_seconds(ns: int) -> float:
    return ns / NS_PER_S  # int / int is correctly rounded in Python


def step_time(step: int, control_dt: float) -> float:
    """t_k for a fixed control interval, ns-quantized."""
    return ns_to_seconds(step * seconds_to_ns(control_dt))
