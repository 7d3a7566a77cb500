"""Nodes started by `tether launch` stop when the launcher dies, however it dies.

The launcher puts its pid in the nodes' environment (``ENV``). A node started that way asks
the kernel (Linux ``prctl(PR_SET_PDEATHSIG)``) for SIGTERM when its parent goes. Every node
already treats SIGTERM as a clean stop, so a launcher killed with SIGKILL leaves no orphans
behind: they stop on their own and the recorder still finishes its file. A node started by
hand has no such variable and is not tied to anything.
"""
from __future__ import annotations

import ctypes
import os
import signal

ENV = 'TETHER_LAUNCHER_PID'
_PR_SET_PDEATHSIG = 1


def follow_launcher() -> None:
    """Call first thing in a node process: from here on, the launcher's death is a SIGTERM."""
    launcher = os.environ.get(ENV)
    if not launcher:
        return
    if ctypes.CDLL(None, use_errno=True).prctl(_PR_SET_PDEATHSIG, signal.SIGTERM) != 0:
        raise OSError(ctypes.get_errno(), 'prctl(PR_SET_PDEATHSIG) failed')
    if os.getppid() != int(launcher):   # it died before the request: nobody will send the signal
        os.kill(os.getpid(), signal.SIGTERM)
