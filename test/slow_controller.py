"""TEST-ONLY: the half-spring controller node with a law that takes delay_s per step, to make
a realtime run overrun. Same node name and topics as the real one."""
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from tether_control.nodes.controller import Controller  # noqa: E402
from tether_sim.nodes.runtime import node_main  # noqa: E402


class Slow(Controller):
    def __init__(self):
        super().__init__('thruster_half_spring')
        delay = self.node.declare_parameter('delay_s', 0.25).value
        law = self.loop.law

        class Delayed:
            def command(self, snap):
                time.sleep(delay)
                return law.command(snap)
        self.loop.law = Delayed()


if __name__ == '__main__':
    sys.exit(node_main(Slow))
