"""Speed benchmarks: particle-steps and bond-visits per second of the force evaluation and of a
whole step, with peak memory. Each case runs in a fresh process (peak RSS is per process).

Definitions: a *force evaluation* is the elastic term (neo-Hookean deformation + force kernels);
a *step* is one velocity-Verlet step with every term of the scene and the observables at the
scene's rate. bond visits = 2 x bonds (each bond is visited from both ends) per kernel pass.
"""
from __future__ import annotations

import json
import math
import resource
import subprocess
import sys
import time

import warp as wp

from .build import CHUNK, build
from .scene import Scene
from .stepper import Stepper


def resolution_for(particles: int) -> int:
    """Lattice resolution whose ball holds about ``particles`` particles: N ~ (4 pi/3) res^3."""
    return max(2, int(round((particles / (4.0 / 3.0 * math.pi)) ** (1.0 / 3.0))))


def run_case(resolution: int, repeats: int = 5, steps: int = 50, precision: str = "float32",
             device: str = "cpu") -> dict:


    scene = Scene.from_dict({"name": "bench", "ball": {"gel": "A10B4"}, "impact": {"velocity_ratio": 1.0},
                             "lattice": {"resolution": resolution}, "run": {"precision": precision, "device": device}})
    sim = build(scene)
    m, st = sim.model, sim.state
    d = m.device

    def sync():
        wp.synchronize_device(d)

    # force evaluation
    for _ in range(3):
        sim.elastic.apply(m, st)
    sync()
    f_times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        for _ in range(steps):
            sim.elastic.apply(m, st)
        sync()
        f_times.append((time.perf_counter() - t0) / steps)
    # whole step: the same Stepper as run_loop (without the host-side chunk bookkeeping)
    stepper = Stepper(sim)

    def step(i):
        stepper.step(i % CHUNK, i)

    for i in range(3):
        step(i)
    sync()
    s_times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        for i in range(steps):
            step(i)
        sync()
        s_times.append((time.perf_counter() - t0) / steps)
    n, b = m.count, m.lattice.bond_count
    f_med = sorted(f_times)[len(f_times) // 2]
    s_med = sorted(s_times)[len(s_times) // 2]
    return {"resolution": resolution, "particles": n, "bonds": b, "precision": precision, "device": d,
            "force_time_min_s": min(f_times), "force_time_median_s": f_med,
            "step_time_min_s": min(s_times), "step_time_median_s": s_med,
            "force_particle_steps_per_s": n / min(f_times), "force_bond_visits_per_s": 2 * b / min(f_times),
            "step_particle_steps_per_s": n / min(s_times), "step_bond_visits_per_s": 2 * b / min(s_times),
            "peak_memory_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0,
            "repeats": repeats, "steps_per_repeat": steps}


def run_isolated(resolution: int, **kw) -> dict:
    """run_case in a fresh interpreter (clean peak memory)."""
    code = ("import json,sys; from gelparticles.bench import run_case; "
            f"print('BENCH'+json.dumps(run_case({resolution}, **{kw!r})))")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    for line in p.stdout.splitlines():
        if line.startswith("BENCH"):
            return json.loads(line[5:])
    raise RuntimeError(f"bench case failed: {p.stderr.strip().splitlines()[-1] if p.stderr.strip() else p.returncode}")
