"""Shared fixtures. Long physics runs are cached per session (several tests read one run); tests
that start real ROS processes use the fixtures of ros_helpers and are marked ``ros`` (those
fixtures mark them by themselves); ``slow`` marks the ones that take long (setup.cfg)."""
import functools

import pytest

from tether_sim.runner import run as run_scenario
from tether_sim.scenario import load_scenario

from ros_helpers import ros_domain, ros_processes  # noqa: F401
from tether_sim.nodes.dds_profile import use_in_this_process

use_in_this_process()   # rclpy in the test process itself (e.g. replay) stays on loopback too


ROS_FIXTURES = {'ros_processes', 'importable_test_modules'}
# The files that take longest (summed test times on a quiet machine, 2026-12-22: reproduce 133 s,
# faults_processes 77, closed_loops 75, viewer 58, node_suite 55, lockstep_processes 48, soak 46),
# first in line: the parallel workers (--dist loadfile hands out files in collection order) start
# on them and finish together, instead of one worker picking a long file up at the end.
LONGEST_FILES = ('test_reproduce.py', 'test_faults_processes.py', 'test_closed_loops.py', 'test_viewer.py',
                 'test_node_suite.py', 'test_lockstep_processes.py', 'test_soak.py')


@pytest.hookimpl(tryfirst=True)   # before -m deselects by marker
def pytest_collection_modifyitems(items):
    for item in items:
        if ROS_FIXTURES & set(getattr(item, 'fixturenames', ())):
            item.add_marker(pytest.mark.ros)
    rank = {name: i for i, name in enumerate(LONGEST_FILES)}
    items.sort(key=lambda item: rank.get(item.path.name, len(rank)))


@functools.lru_cache(maxsize=None)
def _run(name: str, overrides: tuple = ()):
    return run_scenario(load_scenario(name, list(overrides)))


@pytest.fixture(scope='session')
def run():
    """run(name, *overrides) -> RunResult, computed once per session."""
    return lambda name, *overrides: _run(name, tuple(overrides))
