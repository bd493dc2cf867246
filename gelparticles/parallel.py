"""Run independent jobs on local processes (warp's CPU kernels use one core each)."""
from __future__ import annotations

import multiprocessing as mp
from concurrent.futures import ProcessPoolExecutor, as_completed


def map_jobs(fn, jobs: list, workers: int = 1, progress=None) -> list:
    """[fn(*job) for job in jobs], in order, on ``workers`` spawned processes (in this process when
    workers <= 1 or there is one job); ``progress(done, total)`` after each finished job."""
    results = [None] * len(jobs)
    if (workers or 1) > 1 and len(jobs) > 1:
        with ProcessPoolExecutor(max_workers=workers, mp_context=mp.get_context("spawn")) as ex:
            futs = {ex.submit(fn, *job): i for i, job in enumerate(jobs)}
            for done, fut in enumerate(as_completed(futs), 1):
                results[futs[fut]] = fut.result()
                if progress:
                    progress(done, len(jobs))
    else:
        for i, job in enumerate(jobs):
            results[i] = fn(*job)
            if progress:
                progress(i + 1, len(jobs))
    return results
