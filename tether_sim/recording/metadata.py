"""The metadata record that makes a recording self-describing: scenario, versions, ROS distro."""
from __future__ import annotations

import os
from importlib import metadata as importlib_metadata

import yaml

from tether_sim import __version__

METADATA_NAME = 'tether_testbed'

# A pip venv sets no ROS_DISTRO; the rclpy release series names the distro unambiguously.
_DISTRO_BY_RCLPY_MAJOR = {3: 'humble', 4: 'iron', 7: 'jazzy', 9: 'kilted'}


def ros_distro() -> str:
    if os.environ.get('ROS_DISTRO'):
        return os.environ['ROS_DISTRO']
    try:
        major = int(importlib_metadata.version('rclpy').split('.')[0])
    except importlib_metadata.PackageNotFoundError:
        return 'unknown'
    return _DISTRO_BY_RCLPY_MAJOR.get(major, f'unknown (rclpy {major}.x)')


def _rclpy_version() -> str:
    try:
        return importlib_metadata.version('rclpy')
    except importlib_metadata.PackageNotFoundError:
        return 'unknown'


def recording_metadata(scenario: dict | str) -> dict[str, str]:
    """Key-value data for the ``tether_testbed`` metadata record.

    ``scenario`` is the fully resolved scenario, as a mapping or as YAML/JSON text; it is stored
    as YAML text under ``scenario``.
    """
    if isinstance(scenario, str):
        scenario = yaml.safe_load(scenario) or {}
    if not isinstance(scenario, dict):
        raise ValueError('scenario metadata must be a mapping')
    return {
        'scenario': yaml.safe_dump(scenario, sort_keys=False),
        'package_version': __version__,
        'ros_distro': ros_distro(),
        'rclpy_version': _rclpy_version(),
    }


def scenario_from_metadata(record: dict[str, str]) -> dict:
    """The scenario mapping stored by :func:`recording_metadata`."""
    return yaml.safe_load(record.get('scenario', '')) or {}
