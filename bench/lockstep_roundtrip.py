"""Lockstep steps per second over real DDS: simulator + controller (+ monitor) as processes.

Until the core's Simulation lands this drives the test-only toy formation (3 bodies, 3 tethers:
the same message count per step as the 3-body half-spring scenario: 5 state messages + /clock
out, 4 command messages back), so the figure is the plumbing's cost, not the physics'.
Prints figures; asserts nothing.
"""
import argparse
import json
import os
import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO / 'test'))

from ros_helpers import NodeProcess, ros_env, session_domain_id  # noqa: E402

TOY = str(REPO / 'test' / 'toy_lockstep.py')


def run(steps: int, with_monitor: bool, env: dict) -> dict:
    """{role: result line} of one run; the sim's carries the run stats."""
    roles = (['monitor'] if with_monitor else []) + ['controller', 'sim']
    procs = {}
    try:
        for role in roles:
            extra = ['--steps', str(steps)] if role == 'sim' else []
            procs[role] = NodeProcess(role, [sys.executable, TOY, role, *extra], env)
        return {role: json.loads(p.wait_for_line(rf'^{role.upper()}_RESULT (.*)$', timeout=600).group(1))
                for role, p in procs.items()}
    finally:
        for p in procs.values():
            p.stop()


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument('--steps', type=int, default=5000)
    a = p.parse_args()
    domain = int(os.environ.get('TETHER_BENCH_DOMAIN_ID', session_domain_id()))
    with tempfile.TemporaryDirectory() as logs:
        env = ros_env(domain, Path(logs))
        print(f'lockstep round trip, {a.steps} steps, {os.cpu_count()} CPUs, domain {domain}')
        for with_monitor in (False, True):
            res = run(a.steps, with_monitor, env)
            stats = res['sim']['stats']
            rate = stats['steps'] / stats['wall_s']
            cpu = '  '.join(f"{role} {1e3 * r['cpu_s'] / stats['steps']:.3f}" for role, r in res.items())
            label = 'sim + controller + monitor' if with_monitor else 'sim + controller'
            print(f'  {label:28s} {rate:6.0f} steps/s  {1e3 / rate:6.3f} ms/step   CPU ms/step: {cpu}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
