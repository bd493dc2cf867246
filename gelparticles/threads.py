"""One run on several cores (run.threads): the launches of the bond and particle loops split over
disjoint particle ranges, one launch a thread.

warp runs a CPU launch on one thread and releases the GIL while it runs, so launches made at the
same time from several Python threads run on several cores. ``LaunchPool`` keeps ``count - 1``
worker threads beside the caller, each pinned to one core of the calling thread's affinity mask
(Linux; elsewhere unpinned), with SIGINT and SIGTERM blocked there; the main thread takes them
once the phase is over (gelparticles.signals.deferred). ``LaunchPool.run(fn)`` calls ``fn(t)`` on
thread t = 0 (the caller), 1, ... and returns when every thread has finished: one phase; a kernel
that reads what another range wrote starts in the next phase.

``Split`` holds the ranges: contiguous particle ranges with about the same number of bonds each
(the half list's for the pair loop, the full list's for the gather loop), so that every thread has
the same work. A pair kernel of range t scatters to particles of every range: thread t > 0 adds into
a private buffer, and kernels/parts.py adds the buffers in a fixed order. A given thread count
therefore reproduces F(t) bit for bit; other counts add the same terms in another order (float
rounding, tests/test_threads.py).
"""
from __future__ import annotations

import contextlib
import os
import queue
import signal
import threading

import numpy as np

from . import signals

_SIGNALS = {signal.SIGINT, signal.SIGTERM}
#: run.threads = "auto" gives a thread at least this many particles of the estimated count: a
#: phase's hand-over and the launches made once a thread must not outweigh the split
#: (docs/data/threads.json: a whole run on two threads takes less wall time than on one from the
#: smallest ball measured, resolution 4 with 268 particles, up)
PARTICLES_PER_THREAD = 125


def available_cores() -> list[int]:
    """The cores this thread may run on (its affinity mask; every core where there is none)."""
    if hasattr(os, "sched_getaffinity"):
        return sorted(os.sched_getaffinity(0))
    return list(range(os.cpu_count() or 1))


def _pin(core: int | None):
    if core is not None and hasattr(os, "sched_setaffinity"):
        try:
            os.sched_setaffinity(0, {core})
        except OSError:        # a core taken away since the mask was read: run unpinned
            pass


class LaunchPool:
    """``count`` threads: the caller and count - 1 workers, on the first ``count`` cores of the
    caller's mask (``cores``: those cores instead). The workers are pinned to cores 1.. of them;
    the caller to core 0 inside ``with pool.pinned():`` (the runner's loop), its mask given back
    after."""

    def __init__(self, count: int, cores: list[int] | None = None):
        self.count = int(count)
        cores = list(cores) if cores is not None else available_cores()
        self.cores = cores[:self.count] if len(cores) >= self.count else [None] * self.count
        self._queues = [queue.SimpleQueue() for _ in range(self.count - 1)]
        self._done = queue.SimpleQueue()
        self._threads = []
        if self.count > 1:
            for t, q in enumerate(self._queues, 1):
                th = threading.Thread(target=self._work, args=(t, q), daemon=True, name=f"gelparticles-launch-{t}")
                th.start()
                self._threads.append(th)

    def _work(self, t: int, q):
        if hasattr(signal, "pthread_sigmask"):
            signal.pthread_sigmask(signal.SIG_BLOCK, _SIGNALS)
        _pin(self.cores[t])
        while True:
            fn = q.get()
            if fn is None:
                return
            try:
                fn(t)
                self._done.put(None)
            except BaseException as err:     # handed to the caller, which raises it
                self._done.put(err)

    def run(self, fn):
        """fn(t) on every thread t; returns once all have finished. SIGINT and SIGTERM are taken
        after that (gelparticles.signals.deferred; a no-op inside a block that defers them
        already, the runner's chunk), so no thread is still writing when the caller acts on them
        and no hand-over is lost to an exception raised in the middle of it."""
        if self.count == 1:
            fn(0)
            return
        if not self._threads:
            raise RuntimeError("the launch pool is closed")
        with signals.deferred():
            for q in self._queues:
                q.put(fn)
            errors = []
            try:
                fn(0)
            except BaseException as err:
                errors.append(err)
            for _ in range(self.count - 1):
                r = self._done.get()
                if r is not None:
                    errors.append(r)
        if errors:
            raise errors[0]

    @contextlib.contextmanager
    def pinned(self):
        """The calling thread pinned to the pool's core 0 while the block runs."""
        mask = None
        if self.count > 1 and self.cores[0] is not None and hasattr(os, "sched_getaffinity"):
            mask = os.sched_getaffinity(0)
            _pin(self.cores[0])
        try:
            yield self
        finally:
            if mask is not None:
                try:
                    os.sched_setaffinity(0, mask)
                except OSError:
                    pass

    def close(self):
        """Stop the workers (idempotent)."""
        for q in self._queues:
            q.put(None)
        for th in self._threads:
            th.join()
        self._threads = []
        self._queues = []

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False


def balanced_ranges(offsets: np.ndarray, count: int) -> list[tuple[int, int]]:
    """``count`` contiguous ranges [a, b) of the N = len(offsets) - 1 particles of a CSR bond list
    with about the same number of bonds each (a range may be empty when N < count)."""
    offsets = np.asarray(offsets, dtype=np.int64)
    n = len(offsets) - 1
    targets = offsets[-1] * np.arange(1, count) / count
    cuts = np.searchsorted(offsets[1:], targets, side="left") + 1
    edges = np.maximum.accumulate(np.concatenate([[0], np.clip(cuts, 0, n), [n]]))
    return [(int(edges[k]), int(edges[k + 1])) for k in range(count)]


class Split:
    """A pool and the particle ranges of one bond list (CSR ``offsets``, host array (N + 1,))."""

    def __init__(self, pool: LaunchPool, offsets: np.ndarray):
        self.pool = pool
        self.count = pool.count
        self.ranges = balanced_ranges(offsets, self.count)

    def parts(self, dtype, n: int, device, rows: int | None = None):
        """Private buffers of threads 1.. (count - 1, n) of ``dtype``, zero; ``rows`` of them."""
        import warp as wp
        return wp.zeros((self.count - 1 if rows is None else rows, n), dtype=dtype, device=device)

    def run(self, fn):
        """fn(t, first, size) on every thread t for its range [first, first + size)."""
        ranges = self.ranges
        self.pool.run(lambda t: fn(t, ranges[t][0], ranges[t][1] - ranges[t][0]))
