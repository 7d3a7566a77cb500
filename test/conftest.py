"""Fixtures for tests that start real ROS processes (see ros_helpers)."""
from ros_helpers import ros_domain, ros_processes  # noqa: F401
