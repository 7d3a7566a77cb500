"""Lowering a process's priority moves every thread, those started before the call included."""
import json
import subprocess
import sys

CHILD = '''
import json, os, threading
from tether_sim.nodes.priority import lower_process_priority
started, stop = threading.Event(), threading.Event()
def wait():
    started.set()
    stop.wait()
thread = threading.Thread(target=wait)
thread.start()
started.wait()
before = {t: os.getpriority(os.PRIO_PROCESS, int(t)) for t in os.listdir('/proc/self/task')}
lower_process_priority(int(os.environ['INCREMENT']))
after = {t: os.getpriority(os.PRIO_PROCESS, int(t)) for t in os.listdir('/proc/self/task')}
stop.set()
thread.join()
print(json.dumps([len(before), sorted(after[t] - before[t] for t in before)]))
'''


def test_every_thread_is_lowered_not_only_the_calling_one():
    for increment in (3, 7):
        out = subprocess.run([sys.executable, '-c', CHILD], env={'INCREMENT': str(increment)},
                             capture_output=True, text=True, timeout=60, check=True).stdout
        threads, raised = json.loads(out)
        assert threads >= 2 and raised == [increment] * threads
