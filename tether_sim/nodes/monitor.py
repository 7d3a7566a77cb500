"""Monitor node: the metric vocabulary, live, from the state topics alone.

Follows the run (SnapshotListener), rebuilds it step by step (RunSeries, with the applied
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
from geometry_msgs.msg import WrenchStamped
from rclpy.duration import Duration
from std_msgs.msg import Float64

from tether_msgs_py import qos, topics
from tether_msgs_py.metrics import flatten, metric_messages, metrics_message
from tether_msgs_py.run_series import RunSeries, applied_topics
from tether_sim.analysis.run_summary import RunMetrics
from tether_sim.nodes.listener import SnapshotListener
from tether_sim.nodes.published_counts import PublishedCounter
from tether_sim.nodes.runtime import EXIT_FAILED, EXIT_OK, FOLLOWER_BATCH_S, make_node, node_main, subscribe_parts
from tether_sim.outputs import save_series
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
        self.run_series: RunSeries | None = None
        self._next_publish = 0.0
        self._metrics_pub = self.node.create_publisher(DiagnosticArray, topics.METRICS, qos.METRICS)
        self._metric_pubs = {}
        self.counter = PublishedCounter(self.node)
        self.listener = SnapshotListener(self.node, self._on_snapshot, self._on_description,
                                         on_part=lambda topic, part: self.run_series.add(topic, part),
                                         batch_s=batch_s)

    def _on_description(self, desc) -> None:
        self.run_series = RunSeries(desc)
        self.metrics = RunMetrics(load_scenario(desc.scenario))
        for topic in applied_topics(desc):
            subscribe_parts(self.node, WrenchStamped, topic, self.run_series.add_applied, qos.STREAM)

    def _on_snapshot(self, snap) -> None:
        if snap.t >= self._next_publish and self.run_series.steps_received > 1:
            self._publish(snap.t, self.metrics(self.run_series)[1])
            self._next_publish = snap.t + self.period

    def _publish(self, t: float, metrics: dict) -> None:
        flat = flatten(metrics, self.run_series.description.body_names)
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
            r = self.run_series
            return r is not None and r.last is not None and r.last.step >= int(final['step']) \
                and r.thrust_missing == 0
        complete = self.listener.waiter.spin_until(done, FINAL_WAIT_S)
        if self.run_series is None or self.run_series.last is None:
            print('error: monitor: the run ended before any step arrived', file=sys.stderr, flush=True)
            return EXIT_FAILED
        summary = self.metrics.summary(self.run_series)
        summary['simulator'] = {'state': final['state'], 'message': final.get('message', '')}
        if not complete:
            summary['incomplete'] = (f'last step received {self.run_series.last.step} of {final["step"]}, '
                                     f'{self.run_series.thrust_missing} applied-thrust messages missing')
        self._publish(self.run_series.last.t, summary['metrics'])
        self.counter.declare()
        self.counter.publisher.wait_for_all_acked(Duration(seconds=2.0))
        self._write(summary)
        print('MONITOR_SUMMARY ' + json.dumps(summary), flush=True)
        return EXIT_OK if complete and final['state'] == 'finished' else EXIT_FAILED

    def _write(self, summary: dict) -> None:
        if self.summary_path:
            Path(self.summary_path).write_text(json.dumps(summary, indent=2) + '\n')
        if self.series_path and self.run_series.formation:
            setup = self.metrics.setup
            save_series(Path(self.series_path), self.run_series.series, self.metrics.scenario.data,
                        setup.cone_angle, setup.nu_dot, setup.control_dt)


def main(args=None) -> int:
    return node_main(Monitor, args)


if __name__ == '__main__':
    sys.exit(main())
