"""Whole runs on one thread and on several (run.threads), side by side: wall time and how far F(t)
moves between thread counts.

    python studies/threads_study.py --resolution 8,10,12,16 --threads 1,2 --repeats 2 \\
        --json docs/data/threads.json

Runs: the Fig. 2(c) scene at V/Vc = 1.0, nu = 0.499, a 0.33 tau_c window, build included, the runs
of each resolution alternating between the counts (the min and median of ``--repeats``). One
thread replays each chunk as a graph (gelparticles.runner); more threads launch step by step. The
F(t) figures compare each count with the first: F_m, and gelparticles.analysis.relative_l2 of the
raw and of the smoothed F/Fc; ``same_bits`` says whether the repeats of a count gave the same F(t).
``build_s``: a build with the rest frequency cached (the first count's); ``spectrum_solve_s``: the
Lanczos solve the cache saves.
"""
from __future__ import annotations

import argparse
import json
import sys
import time
import warnings
from pathlib import Path

import numpy as np


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--resolution", default="8,10,12,16")
    p.add_argument("--threads", default="1,2")
    p.add_argument("--velocity-ratio", type=float, default=1.0)
    p.add_argument("--repeats", type=int, default=2)
    p.add_argument("--json", required=True)
    a = p.parse_args(argv)
    warnings.simplefilter("ignore")
    from gelparticles.analysis import relative_l2
    from gelparticles.build import build
    from gelparticles.terms import _stable_frequency_sq
    from gelparticles.runner import simulate
    from gelparticles.scene import Scene
    from gelparticles.threads import available_cores

    counts = [int(t) for t in a.threads.split(",")]
    rows = []
    for res in [int(r) for r in a.resolution.split(",")]:
        runs = {n: [] for n in counts}
        for _ in range(a.repeats):
            for n in counts:
                sc = Scene.from_toml("fig2c", [f"lattice.resolution={res}", f"impact.velocity_ratio={a.velocity_ratio}",
                                               "ball.poissons_ratio=0.499", "analysis.smoothing=0.33",
                                               f"run.threads={n}"])
                t0 = time.perf_counter()
                r = simulate(sc)
                runs[n].append((time.perf_counter() - t0, r))
        ref = runs[counts[0]][0][1]
        # the build with the rest frequency cached, and the Lanczos solve the cache saves
        sc = ref.scene
        t0 = time.perf_counter()
        sim = build(sc)
        build_s = time.perf_counter() - t0
        t0 = time.perf_counter()
        _stable_frequency_sq(sim.model, sim.spectrum_terms)
        solve_s = time.perf_counter() - t0
        sim.close()
        s_ref, f_ref = ref.smoothed_nd()
        tau, Fc = ref.scene.scales.time, ref.scene.scales.force
        row = {"resolution": res, "particles": int(ref.params["particles"]), "steps": len(ref.t), "counts": [],
               "build_s": build_s, "spectrum_solve_s": solve_s}
        for n in counts:
            walls = sorted(w for w, _ in runs[n])
            r = runs[n][0][1]
            s, f = r.smoothed_nd()
            row["counts"].append({
                "threads": n, "wall_min_s": walls[0], "wall_median_s": walls[len(walls) // 2],
                "steps": len(r.t), "status": r.status, "peak_force_nd": r.summary()["peak_force_nd"],
                "peak_force_rel_to_first": r.summary()["peak_force_nd"] / ref.summary()["peak_force_nd"] - 1,
                "smoothed_force_l2_to_first": relative_l2(s_ref, f_ref, s, f),
                "raw_force_l2_to_first": relative_l2(ref.t / tau, ref.force / Fc, r.t / tau, r.force / Fc),
                "same_bits": all(np.array_equal(r.force, q.force) for _, q in runs[n][1:]),
                "wall_ratio_to_first": walls[0] / min(w for w, _ in runs[counts[0]])})
            print(res, row["counts"][-1], flush=True)
        rows.append(row)
    cmd = " ".join(["python studies/threads_study.py", *(argv if argv is not None else sys.argv[1:])])
    Path(a.json).write_text(json.dumps({"command": cmd, "cores": len(available_cores()), "rows": rows}, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
