"""`tether launch`: a whole scenario as separate ROS 2 processes on a ROS domain of their own.

Starts the recorder (with --record) first, then the monitor, the scenario's controllers and the
simulator, each as its own process (`python -m <module> --ros-args ...`), all given the same
resolved scenario file; waits for the simulator to finish, lets the monitor deliver its summary,
finishes the recording, and stops everything. Ctrl-C or SIGTERM stops every node cleanly; a
node that dies is named with why (its error lines), the rest are stopped (SIGINT, SIGTERM,
then SIGKILL to each process group), and the exit status is non-zero.

The domain id is claimed with an exclusive lock on a file per id (``domain_lock_path``), held
for the whole launch, so concurrent launches on one machine never share a domain. Every node
inherits the locked descriptor, so the id stays claimed while any of them lives, even if the
launcher itself is killed.
"""
from __future__ import annotations

import fcntl
import json
import os
import random
import signal
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

import yaml

from tether_sim.console import EXIT_FAILED, EXIT_INTERRUPTED
from tether_sim.nodes import dds_profile, exit_watchdog, launcher_death
from tether_sim.scenario import Scenario, load_scenario

NODE_MODULES = {
    'simulator': 'tether_sim.nodes.simulator',
    'monitor': 'tether_sim.nodes.monitor',
    'recorder': 'tether_sim.nodes.recorder',
    'viewer': 'tether_sim.nodes.viewer',
}
CONTROLLER_MODULE = 'tether_control.nodes.controller'   # every law's node: -p law:=NAME
# Nodes a run does not depend on: their failing or dying is reported, the run goes on.
OPTIONAL_NODES = ('viewer',)
DOMAIN_IDS = range(150, 230)   # away from the tests' 100-120 and ROS defaults
STOP_GRACE_S = 10.0
EXIT_AFTER_SUMMARY_S = 5.0   # beyond the stop grace: teardown after the simulator's summary line


class DomainBusy(RuntimeError):
    """No domain id could be claimed: each is held by another launch on this machine."""


def isolated_env(domain_id: int, log_dir: Path, interface: str | None = None) -> dict:
    """Environment for every node: own domain, explicit RMW, DDS sockets and discovery on
    loopback and shared memory only, or also on ``interface`` (nodes/dds_profile.py)."""
    env = dict(os.environ)
    env.update(ROS_DOMAIN_ID=str(domain_id), RMW_IMPLEMENTATION='rmw_fastrtps_cpp', PYTHONUNBUFFERED='1',
               ROS_LOG_DIR=str(log_dir), **dds_profile.dds_env(interface))
    env.pop('ROS_STATIC_PEERS', None)
    if not interface:
        env.pop(dds_profile.ENV_INTERFACE, None)
    return env


def domain_lock_path(domain_id: int) -> Path:
    return Path(tempfile.gettempdir()) / f'tether_ros_domain_{domain_id}.lock'


def candidate_domain_ids() -> list[int]:
    """TETHER_DOMAIN_ID names one id; TETHER_DOMAIN_IDS=LO-HI narrows the pool (e.g. for tests
    that share a machine); else DOMAIN_IDS, in random order so launches rarely contend."""
    if 'TETHER_DOMAIN_ID' in os.environ:
        return [int(os.environ['TETHER_DOMAIN_ID'])]
    pool = DOMAIN_IDS
    if 'TETHER_DOMAIN_IDS' in os.environ:
        lo, hi = (int(x) for x in os.environ['TETHER_DOMAIN_IDS'].split('-'))
        pool = range(lo, hi + 1)
    return random.Random(os.getpid() ^ time.time_ns()).sample(list(pool), len(pool))


def claim_domain_id():
    """(domain id, open lock file): the first candidate whose lock no other process holds. The
    kernel drops the lock when its holder exits, however it exits, so no lock outlives a launch."""
    ids = candidate_domain_ids()
    for domain_id in ids:
        try:
            lock = open(domain_lock_path(domain_id), 'a')
        except OSError:
            continue   # e.g. another user's lock file
        try:
            fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            lock.close()
            continue
        return domain_id, lock
    raise DomainBusy(f'ROS domain {ids[0]} is in use by another tether launch (lock {domain_lock_path(ids[0])})'
                     if len(ids) == 1 else f'every ROS domain id {min(ids)}-{max(ids)} is in use by another '
                     f'tether launch')


def describe_exit(code: int | None) -> str:
    if code is None:
        return 'did not stop'
    if code < 0:
        return f'was killed by {signal.Signals(-code).name}'
    return f'exited with {code}' + (' (interrupted)' if code == EXIT_INTERRUPTED else '')


@dataclass
class Node:
    name: str
    proc: subprocess.Popen
    log: Path

    def output(self) -> str:
        return self.log.read_text(errors='replace') if self.log.exists() else ''

    def exit_watchdog(self) -> dict | None:
        """What its exit watchdog reported, if it had to end the process (nodes/exit_watchdog)."""
        for line in self.output().splitlines():
            if line.startswith(exit_watchdog.MARKER + ' '):
                return json.loads(line.split(' ', 1)[1])
        return None

    def why(self) -> list[str]:
        """Its error lines (ERROR logs, ``error:``), else its last lines (e.g. a traceback's)."""
        lines = [ln for ln in self.output().splitlines() if ln.strip()]
        errors = [ln for ln in lines if 'ERROR' in ln or ln.startswith('error:')]
        return (errors or lines)[-5:]

    def group_alive(self) -> bool:
        """Whether anything of its process group (it leads one) is still running."""
        self.proc.poll()   # reap the leader: an unreaped exit would still count
        try:
            os.killpg(self.proc.pid, 0)
        except ProcessLookupError:
            return False
        except PermissionError:
            pass
        return True


@dataclass
class LaunchResult:
    exit_code: int
    summary: dict | None       # the monitor's: the JSON object of `tether run --json`
    simulator: dict | None     # the simulator's: steps, sim time, wall time, stale/held replies, overruns
    failed: dict               # node name -> exit code, for nodes that did not end cleanly
    record_report: dict | None
    log_dir: Path
    warnings: list[str] = field(default_factory=list)   # e.g. a node that hung on its way out

    @property
    def series_path(self) -> Path:
        """The series the monitor rebuilt from the wire (series.npz format)."""
        return self.log_dir / 'series.npz'


class Launch:
    """One launch. ``nodes`` (name -> Node, filled as they start) lets a caller, e.g. a fault
    test, see each node's pid and log while ``run()`` supervises; ``node_modules`` replaces
    the module a node is started from (a test-only stand-in under the same node name);
    ``stop_grace_s`` is how long each stop signal is given before the next; ``interface`` opts
    in to DDS on that network interface besides loopback (nodes/dds_profile.py)."""

    def __init__(self, scenario: Scenario, record: str | None = None, realtime: float | None = None,
                 step_timeout: float = 5.0, quiet: bool = False, node_modules: dict | None = None,
                 stop_grace_s: float = STOP_GRACE_S, view: int | None = None, interface: str | None = None):
        self.scenario, self.record, self.realtime, self.view = scenario, record, realtime, view
        self.step_timeout, self.quiet, self.stop_grace_s = step_timeout, quiet, stop_grace_s
        self.modules = NODE_MODULES | {e['law']: CONTROLLER_MODULE for e in scenario['control']['controllers']} \
            | (node_modules or {})
        self.domain_id, self._domain_lock = claim_domain_id()
        self.work = Path(tempfile.mkdtemp(prefix=f'tether_{scenario.name}_'))
        self.env = isolated_env(self.domain_id, self.work / 'ros_log', interface) \
            | {launcher_death.ENV: str(os.getpid())}
        self.scenario_file = self.work / f'{scenario.name}.yaml'   # the loader names a file's scenario by its stem
        self.scenario_file.write_text(yaml.safe_dump(scenario.data, sort_keys=False))
        self.nodes: dict[str, Node] = {}
        self.warnings: list[str] = []
        self._late_exits: set[str] = set()   # nodes that ended badly after their work (_after_its_work)
        self._stopping: int | None = None   # the signal that interrupted the launch

    def _say(self, text: str) -> None:
        if not self.quiet:
            sys.stderr.write(f'launch: {text}\n')
            sys.stderr.flush()

    def _warn(self, text: str) -> None:
        self.warnings.append(text)
        self._say(f'warning: {text}')

    def _start(self, name: str, *ros_args: str) -> Node:
        log = self.work / f'{name}.log'
        argv = [sys.executable, '-m', self.modules[name], '--ros-args', '-p',
                f'scenario:={self.scenario_file}', *ros_args]
        with open(log, 'w') as out:
            proc = subprocess.Popen(argv, env=self.env, stdout=out, stderr=subprocess.STDOUT,
                                    start_new_session=True, pass_fds=(self._domain_lock.fileno(),))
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
            self._domain_lock.close()   # releases the domain id

    def _on_signal(self, signum, frame) -> None:
        self._stopping = signum

    def _run(self) -> LaunchResult:
        self._say(f'scenario {self.scenario.name} on ROS domain {self.domain_id}; logs in {self.work}')
        if self.record:
            from tether_sim.nodes.recorder import recorder_arguments
            # tap: the simulator (recorders:=1) hands it the per-step topics (tether_msgs_py.tap)
            rec = self._start('recorder', *recorder_arguments(self.record, self.scenario.data, tap=True)[1:])
            if not self._wait_for_line(rec, 'recording every topic', 30.0):
                return self._finish(EXIT_FAILED, {'recorder': rec.proc.poll()})
        self._start('monitor', '-p', f'summary_path:={self.work / "summary.json"}',
                    '-p', f'series_path:={self.work / "series.npz"}')
        for entry in self.scenario['control']['controllers']:
            self._start(entry['law'], '-p', f"law:={entry['law']}")
        if self.view is not None:
            self._start_viewer()
        followers = 1 + bool(self.record)   # the monitor, and the recorder
        sim_args = ['-p', f'step_timeout:={self.step_timeout}', '-p', f'followers:={followers}',
                    '-p', f'recorders:={int(bool(self.record))}']
        if self.realtime:
            sim_args += ['-p', 'pacing:=realtime', '-p', f'rate:={self.realtime}']
        self._start('simulator', *sim_args)
        self._say('started ' + ', '.join(f'{n} (pid {node.proc.pid})' for n, node in self.nodes.items()))
        return self._supervise()

    def _start_viewer(self) -> None:
        """The Foxglove viewer on port ``view`` (loopback); if it cannot start (the port is taken),
        say why and run without it."""
        from tether_sim.nodes.viewer import READY_LINE
        viewer = self._start('viewer', '-p', f'port:={self.view}')
        if self._wait_for_line(viewer, READY_LINE, 30.0):
            self._say(next(ln for ln in viewer.output().splitlines() if READY_LINE in ln).replace(READY_LINE, 'viewer on'))
        else:
            self._say(f'viewer did not start ({describe_exit(viewer.proc.poll())}): '
                      + ' / '.join(viewer.why()) + '; the run goes on without it')

    def _supervise(self) -> LaunchResult:
        sim = self.nodes['simulator']
        failed = {}
        progress = _Progress(sim.log, enabled=not self.quiet)
        summarized = None   # when the simulator's summary appeared: it should exit right after
        gone = {n for n in OPTIONAL_NODES if n in self.nodes and self.nodes[n].proc.poll() is not None}
        while sim.proc.poll() is None and self._stopping is None:
            progress.show()
            for name, node in self.nodes.items():
                code = node.proc.poll()
                if code is not None and name != 'simulator' and code != 0 and not self._after_its_work(name, code):
                    if name not in OPTIONAL_NODES:
                        failed[name] = code
                    elif name not in gone:
                        gone.add(name)
                        self._say(f'{name} {describe_exit(code)}; the run goes on without it')
            if summarized is None and self._simulator_summary() is not None:
                summarized = time.monotonic()
            if summarized is not None and time.monotonic() - summarized > self.stop_grace_s + EXIT_AFTER_SUMMARY_S:
                self._say(f'the simulator printed its summary but had not exited '
                          f'{self.stop_grace_s + EXIT_AFTER_SUMMARY_S:g} s later')
                failed['simulator'] = None
            if failed:
                break
            time.sleep(0.1)
        progress.finish()
        if self._stopping is not None:
            self._say(f'interrupted by {signal.Signals(self._stopping).name}: stopping every node')
            return self._finish(EXIT_INTERRUPTED, failed)
        if sim.proc.returncode not in (None, 0):
            failed['simulator'] = sim.proc.returncode
        if failed:
            return self._finish(EXIT_FAILED, failed)
        for name, node in self.nodes.items():   # followers end on the simulator's last status
            if name == 'recorder' or name in OPTIONAL_NODES:
                continue
            try:
                code = node.proc.wait(self.stop_grace_s + 20.0)
            except subprocess.TimeoutExpired:
                code = None
            if code is None and self._work_done(name):
                self._warn(f'node {name} delivered its summary but had not exited {self.stop_grace_s + 20.0:g} s '
                           f'after the run ended; stopping it')
            elif code != 0 and not self._after_its_work(name, code):
                failed[name] = code
        return self._finish(EXIT_FAILED if failed else 0, failed)

    def _work_done(self, name: str) -> bool:
        """Whether a node's result is complete whatever its exit: the monitor's summary is on
        disk, the recorder's report says its file is finished."""
        if name == 'monitor':
            return (self.work / 'summary.json').exists()
        if name == 'recorder':
            report = Path(f'{self.record}.counts.json')
            return report.exists() and json.loads(report.read_text())['finished']
        return False

    def _after_its_work(self, name: str, code: int) -> bool:
        """A controller that ends badly once the simulator has said the run finished (every reply
        was in) had done its work: a warning, once, not a failure of the run."""
        from tether_sim.nodes.sim_loop import RUN_FINISHED   # here: the launcher itself needs no rclpy
        if name in ('monitor', 'recorder'):
            return False
        sim = self.nodes.get('simulator')
        if sim is None or f'{RUN_FINISHED} ' not in sim.output():
            return False
        if name not in self._late_exits:
            self._late_exits.add(name)
            self._warn(f'node {name} {describe_exit(code)} after the run had finished (its work was done)')
        return True

    def _note_exit_watchdogs(self) -> None:
        for name, node in self.nodes.items():
            report = node.exit_watchdog()
            if report is not None:
                self._warn(f'node {name} hung on its way out, in "{report["step"]}", after its work was done; '
                           f'its exit watchdog ended it after {report["stuck_s"]:g} s with exit {report["exit_code"]}')

    def _finish(self, code: int, failed: dict) -> LaunchResult:
        for name, exit_code in failed.items():
            why = self.nodes[name].why() if (exit_code or 0) > 0 else []   # a signal death is its own why
            self._say(f'node {name} {describe_exit(exit_code)}' + (':\n    ' + '\n    '.join(why) if why else ''))
        running = [n for n, node in self.nodes.items() if node.proc.poll() is None]
        if code and running:
            sim = self.nodes.get('simulator')
            killed = sim is not None and (sim.proc.poll() or 0) < 0   # it never said the run ended
            self._say(f'stopping {", ".join(running)}'
                      + (': the simulator was killed, so no final status reached them' if killed else ''))
        self._stop_all()
        rec = self.nodes.get('recorder')
        if code == 0 and rec is not None and rec.proc.returncode != 0:
            if self._work_done('recorder'):
                self._warn(f'node recorder finished its file but {describe_exit(rec.proc.returncode)} when stopped')
            else:
                code, failed['recorder'] = EXIT_FAILED, rec.proc.returncode
                self._say(f'node recorder {describe_exit(rec.proc.returncode)} without finishing its file')
        self._note_exit_watchdogs()
        left = [n for n, node in self.nodes.items() if node.group_alive()]
        if left:
            code = code or EXIT_FAILED
            self._say(f'could not stop {", ".join(left)}')
        elif code:
            self._say('every node is stopped')
        summary_file = self.work / 'summary.json'
        summary = json.loads(summary_file.read_text()) if summary_file.exists() else None
        record_report = None
        if self.record and Path(f'{self.record}.counts.json').exists():
            record_report = json.loads(Path(f'{self.record}.counts.json').read_text())
        if summary is None and code == 0:
            code = EXIT_FAILED
            self._say('the monitor wrote no summary')
        return LaunchResult(code, summary, self._simulator_summary(), failed, record_report, self.work,
                            self.warnings)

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
                deadline = time.monotonic() + self.stop_grace_s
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
