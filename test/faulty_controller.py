"""TEST-ONLY: the half-spring controller node that fails at a step, to inject process faults
through `tether launch` (Launch(node_modules={'thruster_half_spring': 'faulty_controller'})).

TETHER_TEST_FAULT=KIND:STEP (the environment, which the launcher passes on): ``crash`` raises
at that step (a traceback, exit 1); ``hang`` stops replying there but stays alive and blocked,
ignoring SIGINT and SIGTERM as a wedged process does, so only SIGKILL ends it.
"""
import os
import signal
import sys
import threading

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from tether_control.nodes.controller import Controller  # noqa: E402
from tether_sim.nodes.runtime import node_main  # noqa: E402


class Faulty(Controller):
    def __init__(self):
        super().__init__('thruster_half_spring')
        kind, step = os.environ['TETHER_TEST_FAULT'].split(':')
        law, at = self.loop.law, int(step)

        class FailingAt:
            def command(self, snap):
                if snap.step == at:
                    if kind == 'crash':
                        raise RuntimeError(f'injected crash at step {at}')
                    for sig in (signal.SIGINT, signal.SIGTERM):
                        signal.signal(sig, signal.SIG_IGN)
                    threading.Event().wait()
                return law.command(snap)
        self.loop.law = FailingAt()


if __name__ == '__main__':
    sys.exit(node_main(Faulty))
