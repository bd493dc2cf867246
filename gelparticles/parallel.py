"""Run independent jobs on local processes, each on cores of its own.

A job run in a worker process is given cores when it starts: the cores free at that moment, shared
evenly among the jobs that start with it (at least one each; a job that asks for a number of threads
gets that many), and its process is confined to them (its affinity mask), so that ``run.threads =
'auto'`` splits the job's launches over exactly those cores (gelparticles.threads). Jobs start in
order of decreasing ``cost`` (the finest rung of a ladder first: it sets the wall time).
"""
from __future__ import annotations

import multiprocessing as mp
import os
from collections import deque
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait

from .threads import available_cores


def _on_cores(fn, cores, job):
    """fn(*job) with this process confined to ``cores`` (given back after)."""
    mask = os.sched_getaffinity(0) if hasattr(os, "sched_getaffinity") else None
    if mask is not None:
        os.sched_setaffinity(0, set(cores))
    try:
        return fn(*job)
    finally:
        if mask is not None:
            os.sched_setaffinity(0, mask)


def share_cores(free: list, starting: int, want: int | None) -> int:
    """How many of the ``free`` cores a job takes when ``starting`` jobs start together: ``want``
    where it asks for a count, else an even share (at least one)."""
    return int(want) if want else max(1, len(free) // max(1, starting))


def map_jobs(fn, jobs: list, workers: int = 1, progress=None, on_result=None, cost=None, want=None) -> list:
    """[fn(*job) for job in jobs], in order, on ``workers`` spawned processes (in this process, with
    every core, when workers <= 1 or there is one job); ``progress(done, total)`` and
    ``on_result(index, result)`` after each finished job, as it finishes. ``cost`` (one number a
    job): the jobs start in order of decreasing cost; ``want`` (a thread count or None a job): the
    cores a job needs (its explicit run.threads). At most ``workers`` jobs run at once, and no more
    than there are cores."""
    results = [None] * len(jobs)
    if (workers or 1) > 1 and len(jobs) > 1:
        order = sorted(range(len(jobs)), key=lambda i: -cost[i]) if cost else list(range(len(jobs)))
        pending = deque(order)
        free = available_cores()
        running = {}
        done_count = 0
        with ProcessPoolExecutor(max_workers=workers, mp_context=mp.get_context("spawn")) as ex:
            try:
                while pending or running:
                    while pending and len(running) < workers and free:
                        i = pending[0]
                        n = share_cores(free, min(workers - len(running), len(pending)), want[i] if want else None)
                        if n > len(free) and running:
                            break           # wait for the cores it asked for
                        take, free = free[:n], free[n:]
                        running[ex.submit(_on_cores, fn, take, jobs[i])] = (i, take)
                        pending.popleft()
                    finished, _ = wait(list(running), return_when=FIRST_COMPLETED)
                    for fut in finished:
                        i, take = running.pop(fut)
                        free = sorted(free + take)
                        results[i] = fut.result()
                        done_count += 1
                        if on_result:
                            on_result(i, results[i])
                        if progress:
                            progress(done_count, len(jobs))
            except KeyboardInterrupt:
                # Ctrl-C reaches the workers with the parent (one process group); SIGTERM may reach
                # the parent alone: pass it on, so each running job keeps its file, and start no more
                pending.clear()
                for f in running:
                    f.cancel()
                for p in list(getattr(ex, "_processes", {}).values()):
                    if p.is_alive():
                        p.terminate()
                raise
    else:
        for i, job in enumerate(jobs):
            results[i] = fn(*job)
            if on_result:
                on_result(i, results[i])
            if progress:
                progress(i + 1, len(jobs))
    return results
