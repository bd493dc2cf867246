"""Run independent jobs on local processes (warp's CPU kernels use one core each)."""
from __future__ import annotations

import multiprocessing as mp
from concurrent.futures import ProcessPoolExecutor, as_completed


def map_jobs(fn, jobs: list, workers: int = 1, progress=None, on_result=None) -> list:
    """[fn(*job) for job in jobs], in order, on ``workers`` spawned processes (in this process when
    workers <= 1 or there is one job); ``progress(done, total)`` and ``on_result(index, result)``
    after each finished job, as it finishes."""
    results = [None] * len(jobs)
    if (workers or 1) > 1 and len(jobs) > 1:
        with ProcessPoolExecutor(max_workers=workers, mp_context=mp.get_context("spawn")) as ex:
            futs = {ex.submit(fn, *job): i for i, job in enumerate(jobs)}
            try:
                for done, fut in enumerate(as_completed(futs), 1):
                    results[futs[fut]] = fut.result()
                    if on_result:
                        on_result(futs[fut], results[futs[fut]])
                    if progress:
                        progress(done, len(jobs))
            except KeyboardInterrupt:
                # Ctrl-C reaches the workers with the parent (one process group); SIGTERM may reach
                # the parent alone: pass it on, so each running job keeps its file, and start no more
                for f in futs:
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
