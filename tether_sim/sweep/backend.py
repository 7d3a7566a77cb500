"""Where sweep chunks run: the backend interface and its local implementations.

A backend applies one picklable, module-level function to independent chunks and yields the
results as they finish, in any order (every result carries its own case keys). That is the
whole contract, so a cluster backend (a job queue, MPI, Dask) only has to provide ``map``:

    class Backend(Protocol):
        workers: int
        def map(self, fn, chunks) -> Iterator: ...
"""
from concurrent.futures import ProcessPoolExecutor, as_completed
from typing import Callable, Iterable, Iterator, Protocol, TypeVar

C = TypeVar('C')
R = TypeVar('R')


class Backend(Protocol):
    workers: int

    def map(self, fn: Callable[[C], R], chunks: Iterable[C]) -> Iterator[R]:
        """Apply fn to every chunk; yield the results in the order they complete."""


class SerialBackend:
    """Run every chunk in this process, one after the other."""

    workers = 1

    def map(self, fn, chunks):
        for chunk in chunks:
            yield fn(chunk)


class LocalProcessBackend:
    """Run chunks in ``workers`` local processes (concurrent.futures)."""

    def __init__(self, workers: int):
        if workers < 1:
            raise ValueError(f'workers: {workers}; allowed: >= 1')
        self.workers = workers

    def map(self, fn, chunks):
        with ProcessPoolExecutor(max_workers=self.workers) as pool:
            futures = [pool.submit(fn, c) for c in chunks]
            for f in as_completed(futures):
                yield f.result()


def local_backend(workers: int) -> Backend:
    return SerialBackend() if workers == 1 else LocalProcessBackend(workers)
