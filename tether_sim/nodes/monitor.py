"""Monitor node: the metric vocabulary, live, from the state topics alone.

Follows the run (SnapshotListener), rebuilds it step by step (RunRebuild, with the applied
thrust or torque joined by stamp), publishes the metrics every ``metrics_period_s`` of sim
time on /monitor/metrics (DiagnosticArray) and /monitor/metric/<name> (Float64), and at the end
prints the summary, the same JSON object as `tether run --json`, as one line
``MONITOR_SUMMARY {...}``; with ``summary_path`` it also writes it there, and with
``series_path`` the rebuilt series (series.npz format, docs/output_format.md).
"""
import json
import sys
from pathlib import Path

from diagnostic_msgs.msg import DiagnosticArray
from std_msgs.msg import Float64

from tether_msgs_py import topics
from tether_msgs_py.metrics import flatten, metric_messages, metrics_message
from tether_sim import models
from tether_sim.console import EXIT_FAILED, EXIT_OK
from tether_sim.nodes import qos
from tether_sim.nodes.listener import SnapshotListener
from tether_sim.nodes.published_counts import PublishedCounter
from tether_sim.nodes.runtime import FOLLOWER_BATCH_S, make_node, node_main
from tether_sim.postprocess.rebuild import RunRebuild
from tether_sim.scenario import load_scenario

NODE_NAME = 'monitor'
FINAL_WAIT_S = 10.0   # after the simulator's last word, for the last messages still in flight


class Monitor:
    def __init__(self):
        self.node = make_node(NODE_NAME, use_sim_time=True)
        p = self.node.declare_parameter
        self.period = p('metrics_period_s', 100.0).value
        self.summary_path = p('summary_path', '').value
        self.series_path = p('series_path', '').value
        batch_s = p('batch_s', FOLLOWER_BATCH_S).value
        self.rebuild: RunRebuild | None = None
        self._next_publish = 0.0
        self._metrics_pub = self.node.create_publisher(DiagnosticArray, topics.METRICS, qos.METRICS)
        self._metric_pubs = {}
        self.counter = PublishedCounter(self.node)
        self.listener = SnapshotListener(self.node, self._on_snapshot, self._on_description,
                                         on_part=lambda topic, part: self.rebuild.add(topic, part),
                                         batch_s=batch_s, follow_applied=True)

    def _on_description(self, desc) -> None:
        # the simulator's resolved scenario: its laws need not be installed here
        scenario = load_scenario(desc.scenario, known_laws_only=False)
        self.rebuild = RunRebuild(desc, models.for_scenario(scenario))

    def _on_snapshot(self, snap) -> None:
        if snap.t >= self._next_publish and self.rebuild.steps_received > 1:
            self._publish(snap.t, self.rebuild.result().metrics)
            self._next_publish = snap.t + self.period

    def _publish(self, t: float, metrics: dict) -> None:
        flat = flatten(metrics, self.rebuild.description.body_names)
        self.counter.publish(self._metrics_pub, metrics_message(t, flat))
        for topic, msg in metric_messages(flat).items():
            if topic not in self._metric_pubs:
                self._metric_pubs[topic] = self.node.create_publisher(Float64, topic, qos.METRICS)
            self.counter.publish(self._metric_pubs[topic], msg)

    def run(self) -> int:
        self.listener.run()
        final = self.listener.final_status

        def done() -> bool:
            # A rigid body's last step can overtake the torque applied over the step before
            # it (DDS orders each topic, not across topics): wait for both.
            r = self.rebuild
            return r is not None and r.last is not None and r.last.step >= int(final['step']) \
                and r.applied_missing == 0
        complete = self.listener.waiter.spin_until(done, FINAL_WAIT_S)
        if self.rebuild is None or self.rebuild.last is None:
            print('error: monitor: the run ended before any step arrived', file=sys.stderr, flush=True)
            return EXIT_FAILED
        result = self.rebuild.result()
        summary = result.summary()
        summary['simulator'] = {'state': final['state'], 'message': final.get('message', '')}
        if not complete:
            summary['incomplete'] = (f'last step received {self.rebuild.last.step} of {final["step"]}, '
                                     f'{self.rebuild.applied_missing} applied-thrust messages missing')
        self._publish(self.rebuild.last.t, summary['metrics'])
        self.counter.finish(self.rebuild.description.recorders)
        self._write(summary, result)
        print('MONITOR_SUMMARY ' + json.dumps(summary), flush=True)
        return EXIT_OK if complete and final['state'] == 'finished' else EXIT_FAILED

    def _write(self, summary: dict, result) -> None:
        if self.summary_path:
            Path(self.summary_path).write_text(json.dumps(summary, indent=2) + '\n')
        if self.series_path:
            result.model.save_series(result.series, Path(self.series_path))


def main(args=None) -> int:
    return node_main(Monitor, args)


if __name__ == '__main__':
    sys.exit(main())
