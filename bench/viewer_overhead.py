"""What watching a lockstep run costs it: steps per second of half_spring_lp40 through the node
suite without a viewer, and with `--view` and a Foxglove client that (a) reads the shipped
layout's topics, (b) subscribes to every channel and then never reads again (a stalled socket).
Sets of the three are interleaved, so a machine's load drifts into all of them alike; prints the
median of the sets and the viewer's largest resident memory. Asserts nothing.
Run: .venv/bin/python bench/viewer_overhead.py [--duration 1000] [--sets 3]
"""
import argparse
import json
import os
import socket
import statistics
import threading
import time

from websockets.sync.client import connect

from tether_sim.launch import Launch
from tether_sim.scenario import load_scenario

LAYOUT_TOPICS = ('/viewer/scene', '/viewer/formation', '/tf', '/tf_static', '/simulator/status',
                 '/monitor/metric/delta_v_total_m_s', '/monitor/metric/strobo_out_of_plane_max_m')


def free_port() -> int:
    with socket.socket() as s:
        s.bind(('127.0.0.1', 0))
        return s.getsockname()[1]


def watch(port: int, topics, stall: bool, stop: threading.Event) -> None:
    """Subscribe to ``topics`` (None: every channel) as they are advertised; read, or stop reading."""
    deadline = time.monotonic() + 60
    while True:
        try:
            ws = connect(f'ws://127.0.0.1:{port}', subprotocols=['foxglove.sdk.v1'], max_size=None,
                         max_queue=1, legacy=True, ping_interval=None)   # stalled: no keepalive either
            break
        except OSError:
            if time.monotonic() > deadline:
                return
            time.sleep(0.2)
    channels, subscribed, next_id = {}, set(), 1
    while not stop.is_set():
        try:
            frame = ws.recv(timeout=0.2)
        except TimeoutError:
            frame = None
        except Exception:   # noqa: BLE001 - the viewer went away at the end of the run
            return
        if isinstance(frame, str) and json.loads(frame)['op'] == 'advertise':
            channels.update({c['topic']: c['id'] for c in json.loads(frame)['channels']})
        want = [t for t in channels if (topics is None or t in topics) and t not in subscribed]
        if want:
            ws.send(json.dumps({'op': 'subscribe', 'subscriptions': [
                {'id': next_id + i, 'channelId': channels[t]} for i, t in enumerate(want)]}))
            next_id += len(want)
            subscribed |= set(want)
        if stall and {'/formation/state', '/formation/thrust_command'} <= subscribed:   # a step's topic, a controller's
            stop.wait()   # never reads again
    ws.close()


def rss_kb(pid: int) -> int:
    with open(f'/proc/{pid}/status') as f:
        return next(int(line.split()[1]) for line in f if line.startswith('VmRSS'))


def cpu_s(pid: int) -> float:
    """User + system CPU seconds of a process so far."""
    with open(f'/proc/{pid}/stat') as f:
        fields = f.read().rsplit(')', 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf('SC_CLK_TCK')


def run(duration: float, mode: str) -> tuple[float, int, dict]:
    port = free_port() if mode != 'none' else None
    launch = Launch(load_scenario('half_spring_lp40', [f'duration={duration}']), quiet=True, view=port)
    stop, peak, cpu = threading.Event(), [0], {}
    if port:
        threading.Thread(target=watch, args=(port, None if mode == 'stalled' else LAYOUT_TOPICS,
                                             mode == 'stalled', stop), daemon=True).start()

    def sample():   # the last reading before each process ends is (within 0.2 s) its total
        while not stop.is_set():
            for name in list(launch.nodes):
                try:
                    pid = launch.nodes[name].proc.pid
                    cpu[name] = cpu_s(pid)
                    if name == 'viewer':
                        peak[0] = max(peak[0], rss_kb(pid))
                except (KeyError, OSError, StopIteration):
                    pass
            time.sleep(0.2)
    threading.Thread(target=sample, daemon=True).start()
    try:
        result = launch.run()
    finally:
        stop.set()
    if result.simulator is None:
        raise SystemExit(f'launch failed: {result.failed}; logs in {result.log_dir}')
    if result.exit_code != 0:   # e.g. a starved monitor lost steps: the simulator's rate still counts
        print(f'  ({mode}: launch exit {result.exit_code}, {result.failed}; logs in {result.log_dir})', flush=True)
    return result.simulator['steps'] / result.simulator['wall_s'], peak[0], cpu


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument('--duration', type=float, default=1000.0, help='simulated seconds per run (0.1 s steps)')
    p.add_argument('--sets', type=int, default=3)
    p.add_argument('--modes', default='none,layout,stalled',
                   help='which runs make a set, comma-separated, from none, layout, stalled (none always)')
    a = p.parse_args()
    modes = ('none', *(m for m in ('layout', 'stalled') if m in a.modes.split(',')))
    rates, peaks, cpus = ({m: [] for m in modes} for _ in range(3))
    for _ in range(a.sets):
        for m in modes:
            rate, peak, cpu = run(a.duration, m)
            rates[m].append(rate)
            peaks[m].append(peak)
            cpus[m].append(cpu)
    steps = a.duration * 10
    base = statistics.median(rates['none'])
    labels = {'none': 'no viewer', 'layout': '--view, client on the layout topics',
              'stalled': '--view, stalled client on every channel'}
    for m in modes:
        med = statistics.median(rates[m])
        names = sorted({n for c in cpus[m] for n in c} - {'viewer'})
        per_step = ', '.join(f'{n} {statistics.median(c.get(n, 0.0) for c in cpus[m]) / steps * 1e6:.0f}'
                             for n in names)
        extra = (f'; viewer CPU median {statistics.median(c.get("viewer", 0.0) for c in cpus[m]):.1f} s a run, '
                 f'RSS max {max(peaks[m]) / 1024:.0f} MB') if m != 'none' else ''
        paired = statistics.median(r / b - 1 for r, b in zip(rates[m], rates['none']))
        print(f'{labels[m]:42s} median {med:7,.0f} steps/s ({100 * (med / base - 1):+.0f}%, median of the '
              f'per-set ratios {100 * paired:+.0f}%; sets {", ".join(f"{r:,.0f}" for r in rates[m])}); '
              f'CPU us a step: {per_step}{extra}')
    print(f'{a.sets} interleaved sets of {int(a.duration * 10)} steps each')


if __name__ == '__main__':
    main()
