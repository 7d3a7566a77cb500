"""Lower the CPU priority of a whole process, the DDS threads rclpy has already started included.

On Linux nice(2) moves the calling thread only. By the time a node reads its parameters,
rclpy.init has started Fast DDS's threads (shared-memory and UDP receive, events), which take
every delivery to this process: left at the old priority they compete with the lockstep
processes as hard as before (measured for the viewer: 17 of its 20 threads stayed at 0, its DDS
threads among them). So every thread is moved by its id; threads started later inherit their
creator's priority.
"""
from __future__ import annotations

import os


def lower_process_priority(increment: int) -> None:
    """Add ``increment`` (>= 0) to the nice value of every thread of this process."""
    for tid in sorted(int(name) for name in os.listdir('/proc/self/task')):
        try:
            os.setpriority(os.PRIO_PROCESS, tid, os.getpriority(os.PRIO_PROCESS, tid) + increment)
        except ProcessLookupError:   # the thread ended meanwhile
            pass
