"""One worker thread that runs submitted calls in order, for work off a node's critical path.

The simulator hands it what only followers read and costs little Python (the beads, /clock,
the throttled copies, the applied thrust): publishing them then overlaps the controllers'
computation instead of delaying the next step. (The views for tools, 0.3 ms of Python a views
step, it draws itself while it waits: here they held the GIL when a reply came.) A call that raises stops the worker; the error is raised again in the
submitting thread at its next ``submit`` or ``drain``, so nothing fails silently.
"""
from __future__ import annotations

import queue
import threading
from collections.abc import Callable


class Background:
    def __init__(self, name: str):
        self._calls: queue.Queue = queue.Queue()
        self._error: BaseException | None = None
        self._thread = threading.Thread(target=self._work, name=name, daemon=True)
        self._thread.start()

    def _work(self) -> None:
        while True:
            call, args = self._calls.get()
            try:
                if self._error is None:
                    call(*args)
            except BaseException as err:   # re-raised where the work was submitted
                self._error = err
            finally:
                self._calls.task_done()

    def _raise(self) -> None:
        if self._error is not None:
            err, self._error = self._error, None
            raise err

    def submit(self, call: Callable, *args) -> None:
        self._raise()
        self._calls.put((call, args))

    def drain(self) -> None:
        """Wait until every submitted call has run; raise the first error one of them raised."""
        self._calls.join()
        self._raise()
