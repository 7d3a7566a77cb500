"""TEST-ONLY: the simulator node that finishes its run, prints its summary, and then does not
exit, blocked and deaf to SIGINT and SIGTERM as a wedged process is; for `tether launch`
(Launch(node_modules={'simulator': 'faulty_simulator'})), which must stop it and say so.
"""
import os
import signal
import sys
import threading

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from tether_sim.nodes.simulator import main  # noqa: E402

if __name__ == '__main__':
    main()
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, signal.SIG_IGN)
    threading.Event().wait()
