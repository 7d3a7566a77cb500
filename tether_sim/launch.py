"""`tether launch`: a whole scenario as separate ROS 2 processes on a ROS domain of their own.

Starts the recorder (with --record) first, then the monitor, the scenario's controllers and the
simulator, each as its own process (`python -m <module> --ros-args ...`), all given the same
resolved scenario file; waits for the simulator to finish, lets the monitor deliver its summary,
finishes the recording, and stops everything. Ctrl-C or SIGTERM stops every node cleanly; a
node that dies is named, the rest are stopped, and the exit status is non-zero.
"""
from __future__ import annotations

import json
import os
import random
import signal
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import yaml

from tether_sim.scenario import Scenario, load_scenario

NODE_MODULES = {
    'simulator': 'tether_sim.nodes.simulator',
    'monitor': 'tether_sim.nodes.monitor',
    'recorder': 'tether_sim.nodes.recorder',
    'thruster_half_spring': 'tether_control.nodes.thruster_half_spring',
    'programmed_reels': 'tether_control.nodes.programmed_reels',
    'constant_tension': 'tether_control.nodes.constant_tension',
    'precession_torque': 'tether_control.nodes.precession_torque',
}
DOMAIN_IDS = range(150, 230)   # away from the tests' 100-120 and ROS defaults
STOP_GRACE_S = 10.0
EXIT_NODE_FAILED, EXIT_INTERRUPTED = 1, 130


def isolated_env(domain_id: int, log_dir: Path) -> dict:
    """Environment for every node: own domain, discovery on this machine only, explicit RMW."""
    env = dict(os.environ)
    env.update(ROS_DOMAIN_ID=str(domain_id), ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST',
               RMW_IMPLEMENTATION='rmw_fastrtps_cpp', PYTHONUNBUFFERED='1', ROS_LOG_DIR=str(log_dir))
    env.pop('ROS_STATIC_PEERS', None)
    return env


def pick_domain_id() -> int:
    """A domain id from DOMAIN_IDS; TETHER_DOMAIN_ID chooses one explicitly."""
    if 'TETHER_DOMAIN_ID' in os.environ:
        return int(os.environ['TETHER_DOMAIN_ID'])
    return random.Random(os.getpid() ^ time.time_ns()).choice(DOMAIN_IDS)


@dataclass
class Node:
    name: str
    proc: subprocess.Popen
    log: Path

    def output(self) -> str:
        return self.log.read_text(errors='replace') if self.log.exists() else ''


@dataclass
class LaunchResult:
    exit_code: int
    summary: dict | None       # the monitor's: the JSON object of `tether run --json`
    simulator: dict | None     # the simulator's: steps, sim time, wall time, stale/held replies, overruns
    failed: dict               # node name -> exit code, for nodes that did not end cleanly
    record_report: dict | None
    log_dir: Path

    @property
    def series_path(self) -> Path:
        """The series the monitor rebuilt from the wire (series.npz format)."""
        return self.log_dir / 'series.npz'


class Launch:
    def __init__(self, scenario: Scenario, record: str | None = None, realtime: float | None = None,
                 step_timeout: float = 5.0, quiet: bool = False):
        self.scenario, self.record, self.realtime = scenario, record, realtime
        self.step_timeout, self.quiet = step_timeout, quiet
        self.work = Path(tempfile.mkdtemp(prefix=f'tether_{scenario.name}_'))
        self.domain_id = pick_domain_id()
        self.env = isolated_env(self.domain_id, self.work / 'ros_log')
        self.scenario_file = self.work / f'{scenario.name}.yaml'   # the loader names a file's scenario by its stem
        self.scenario_file.write_text(yaml.safe_dump(scenario.data, sort_keys=False))
        self.nodes: dict[str, Node] = {}
        self._stopping = False

    def _say(self, text: str) -> None:
        if not self.quiet:
            sys.stderr.write(f'launch: {text}\n')
            sys.stderr.flush()

    def _start(self, name: str, *ros_args: str) -> Node:
        log = self.work / f'{name}.log'
        argv = [sys.executable, '-m', NODE_MODULES[name], '--ros-args', '-p',
                f'scenario:={self.scenario_file}', *ros_args]
        with open(log, 'w') as out:
            proc = subprocess.Popen(argv, env=self.env, stdout=out, stderr=subprocess.STDOUT,
                                    start_new_session=True)
        node = Node(name, proc, log)
        self.nodes[name] = node
        return node

    def _wait_for_line(self, node: Node, text: str, timeout: float) -> bool:
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if text in node.output():
                return True
            if node.proc.poll() is not None:
                return False
            time.sleep(0.05)
        return False

    def run(self) -> LaunchResult:
        old = {s: signal.signal(s, self._on_signal) for s in (signal.SIGINT, signal.SIGTERM)}
        try:
            return self._run()
        finally:
            for s, h in old.items():
                signal.signal(s, h)
            self._stop_all()

    def _on_signal(self, signum, frame) -> None:
        self._stopping = True

    def _run(self) -> LaunchResult:
        self._say(f'scenario {self.scenario.name} on ROS domain {self.domain_id}; logs in {self.work}')
        if self.record:
            from tether_sim.nodes.recorder import recorder_arguments
            rec = self._start('recorder', *recorder_arguments(self.record, self.scenario.data)[1:])
            if not self._wait_for_line(rec, 'recording every topic', 30.0):
                return self._finish(EXIT_NODE_FAILED, {'recorder': rec.proc.poll()})
        self._start('monitor', '-p', f'summary_path:={self.work / "summary.json"}',
                    '-p', f'series_path:={self.work / "series.npz"}')
        for entry in self.scenario['control']['controllers']:
            self._start(entry['law'])
        followers = 1 + bool(self.record)   # the monitor, and the recorder
        sim_args = ['-p', f'step_timeout:={self.step_timeout}', '-p', f'followers:={followers}']
        if self.realtime:
            sim_args += ['-p', 'pacing:=realtime', '-p', f'rate:={self.realtime}']
        self._start('simulator', *sim_args)
        self._say('started ' + ', '.join(self.nodes))
        return self._supervise()

    def _supervise(self) -> LaunchResult:
        sim = self.nodes['simulator']
        failed = {}
        progress = _Progress(sim.log, enabled=not self.quiet)
        while sim.proc.poll() is None and not self._stopping:
            progress.show()
            for name, node in self.nodes.items():
                code = node.proc.poll()
                if code is not None and name != 'simulator' and code != 0:
                    failed[name] = code
            if failed:
                break
            time.sleep(0.1)
        progress.finish()
        if self._stopping:
            self._say('interrupted: stopping every node')
            return self._finish(EXIT_INTERRUPTED, failed)
        if sim.proc.returncode not in (None, 0):
            failed['simulator'] = sim.proc.returncode
        if failed:
            return self._finish(EXIT_NODE_FAILED, failed)
        for name, node in self.nodes.items():   # followers end on the simulator's last status
            if name == 'recorder':
                continue
            try:
                code = node.proc.wait(STOP_GRACE_S + 20.0)
            except subprocess.TimeoutExpired:
                code = None
            if code != 0:
                failed[name] = code
        return self._finish(EXIT_NODE_FAILED if failed else 0, failed)

    def _finish(self, code: int, failed: dict) -> LaunchResult:
        for name, exit_code in failed.items():
            last = [ln for ln in self.nodes[name].output().splitlines() if ln.strip()][-5:]
            self._say(f'node {name} ' + ('did not stop' if exit_code is None else f'exited with {exit_code}')
                      + (':\n    ' + '\n    '.join(last) if last else ''))
        self._stop_all()
        summary_file = self.work / 'summary.json'
        summary = json.loads(summary_file.read_text()) if summary_file.exists() else None
        record_report = None
        if self.record and Path(f'{self.record}.counts.json').exists():
            record_report = json.loads(Path(f'{self.record}.counts.json').read_text())
        if summary is None and code == 0:
            code = EXIT_NODE_FAILED
            self._say('the monitor wrote no summary')
        return LaunchResult(code, summary, self._simulator_summary(), failed, record_report, self.work)

    def _simulator_summary(self) -> dict | None:
        sim = self.nodes.get('simulator')
        for line in (sim.output().splitlines() if sim else []):
            if line.startswith('SIMULATOR_SUMMARY '):
                return json.loads(line.split(' ', 1)[1])
        return None

    def _stop_all(self) -> None:
        """SIGINT to every node still running (recorder last), then SIGTERM, then SIGKILL."""
        order = [n for n in self.nodes if n != 'recorder'] + (['recorder'] if 'recorder' in self.nodes else [])
        for group in ([n for n in order if n != 'recorder'], ['recorder']):
            for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGKILL):
                alive = [self.nodes[n] for n in group if n in self.nodes and self.nodes[n].proc.poll() is None]
                if not alive:
                    break
                for node in alive:
                    try:
                        os.killpg(node.proc.pid, sig)
                    except ProcessLookupError:
                        pass
                deadline = time.monotonic() + STOP_GRACE_S
                while time.monotonic() < deadline and any(n.proc.poll() is None for n in alive):
                    time.sleep(0.05)


class _Progress:
    """The simulator's latest PROGRESS line on stderr: one updating line on a terminal, else a
    plain line every LOG_EVERY_S."""

    LOG_EVERY_S = 10.0

    def __init__(self, log: Path, enabled: bool):
        self.log, self.enabled = log, enabled
        self.tty = sys.stderr.isatty()
        self.last_text, self.last_time, self.shown = '', 0.0, False

    def show(self) -> None:
        if not self.enabled or not self.log.exists():
            return
        lines = [ln for ln in self.log.read_text(errors='replace').splitlines()[-20:] if ln.startswith('PROGRESS ')]
        if not lines:
            return
        step, total, rate = (int(x) for x in lines[-1].split()[1:4])
        left = (total - step) / rate if rate else float('inf')
        text = f'launch: step {step}/{total} ({100.0 * step / max(total, 1):.1f}%, {rate} steps/s, ~{left:.0f} s left)'
        now = time.monotonic()
        if text == self.last_text or (not self.tty and now - self.last_time < self.LOG_EVERY_S):
            return
        sys.stderr.write(('\r' + text + ' ') if self.tty else text + '\n')
        sys.stderr.flush()
        self.last_text, self.last_time, self.shown = text, now, True

    def finish(self) -> None:
        if self.shown and self.tty:
            sys.stderr.write('\n')


def launch(scenario_ref: str, overrides=(), **kwargs) -> LaunchResult:
    return Launch(load_scenario(scenario_ref, overrides), **kwargs).run()
