"""The ``offered_qos_profiles`` channel metadata, in the YAML layout rosbag2 (version 9+) writes.

A YAML sequence with one map per publisher: policies by their short names ('reliable',
'transient_local', ...) and durations as {sec, nsec}. Pure: takes anything shaped like
rclpy's QoSProfile (policy enums with ``short_key``, durations with ``nanoseconds``).
"""
from __future__ import annotations

import yaml

_POLICIES = ('history', 'reliability', 'durability', 'liveliness')
_DURATIONS = ('deadline', 'lifespan', 'liveliness_lease_duration')
_KEY_ORDER = ('history', 'depth', 'reliability', 'durability', 'deadline', 'lifespan',
              'liveliness', 'liveliness_lease_duration', 'avoid_ros_namespace_conventions')


def _duration(nanoseconds: int) -> dict[str, int]:
    return {'sec': nanoseconds // 1_000_000_000, 'nsec': nanoseconds % 1_000_000_000}


def _profile_map(profile) -> dict:
    values = {name: getattr(profile, name).short_key for name in _POLICIES}
    values.update({name: _duration(getattr(profile, name).nanoseconds) for name in _DURATIONS})
    values['depth'] = int(profile.depth)
    values['avoid_ros_namespace_conventions'] = bool(profile.avoid_ros_namespace_conventions)
    return {key: values[key] for key in _KEY_ORDER}


def dump(profiles) -> str:
    """YAML text for a channel's ``offered_qos_profiles``."""
    return yaml.safe_dump([_profile_map(p) for p in profiles], sort_keys=False)


def load(text: str) -> list[dict]:
    """Parse ``offered_qos_profiles``: one dict per profile, durations as nanoseconds."""
    profiles = yaml.safe_load(text) or []
    if not isinstance(profiles, list):
        raise ValueError('offered_qos_profiles is not a YAML sequence')
    return [{key: (value['sec'] * 1_000_000_000 + value['nsec'] if key in _DURATIONS else value)
             for key, value in profile.items()} for profile in profiles]
