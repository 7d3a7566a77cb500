"""Simulator node: integrates a scenario with the core and serves its state on sim time.

Publishes /clock and the state topics every control step (docs/interfaces.md), applies the
controllers' commands as a zero-order hold over the next interval, and stops at the end of the
scenario with a summary (exit 0). Parameters: ``scenario``, ``overrides`` (see scenario_param),
``pacing`` (lockstep | realtime), ``rate`` (realtime factor), ``step_timeout`` and
``startup_timeout`` (s, lockstep), ``markers_every`` (steps, 0 = off), ``start_paused``,
``followers`` (how many non-controller nodes, monitor and recorder, must be listening before
step 0 goes out), ``recorders`` (how many of them take the recording tap, tether_msgs_py.tap:
the per-step topics and the commands taken, handed to them in batches, with the views, /tf and
markers included every ``views_every`` steps, default 10), ``view_rate`` (Hz of
wall time: without a recorder, the views go out at most this often; 0 = every step).
"""
import json
import sys

from tether_sim import models
from tether_sim.console import EXIT_OK
from tether_sim.core.command_guard import CommandGuard
from tether_sim.nodes.runtime import make_node, node_main
from tether_sim.nodes.scenario_param import controller_names, declare_scenario
from tether_sim.nodes.sim_loop import LOCKSTEP, SimulatorLoop

NODE_NAME = 'simulator'


class Simulator:
    def __init__(self):
        self.node = make_node(NODE_NAME, use_sim_time=True)   # follows the /clock it publishes
        self.scenario = declare_scenario(self.node)
        p = self.node.declare_parameter
        log = self.node.get_logger()
        self.guard = CommandGuard(report=lambda kind, text: log.warning(f'{text} [{kind}; counting further ones]'))
        model = models.for_scenario(self.scenario)
        self.sim = model.simulation(self.guard)
        self.loop = SimulatorLoop(
            self.node, self.sim, model.wire, controller_names(self.scenario),
            scenario=self.scenario.data | {'name': self.scenario.name},
            pacing=p('pacing', LOCKSTEP).value, rate=p('rate', 1.0).value,
            step_timeout=p('step_timeout', 5.0).value, startup_timeout=p('startup_timeout', 30.0).value,
            markers_every=p('markers_every', 10).value, start_paused=p('start_paused', False).value,
            followers=p('followers', 0).value, recorders=p('recorders', 0).value,
            view_rate=p('view_rate', 30.0).value, views_every=p('views_every', 10).value)

    def run(self) -> int:
        self.node.get_logger().info(f'scenario {self.scenario.name}: waiting for controllers '
                                    f'{list(self.loop.description.controllers)}')
        stats = self.loop.run()
        summary = {'scenario': self.scenario.name, **stats.as_dict(),
                   'rejected_commands': dict(self.guard.counts)}
        print('SIMULATOR_SUMMARY ' + json.dumps(summary), flush=True)
        return EXIT_OK


def main(args=None) -> int:
    return node_main(Simulator, args)


if __name__ == '__main__':
    sys.exit(main())
