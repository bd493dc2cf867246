"""The same sweep on local processes and on a local Dask cluster, side by side: wall time, and the
rows' agreement (a run's F_m does not depend on where it ran, for a given thread count).

    python studies/dask_sweep.py --resolution 10 --velocity-ratio 0.5,0.8,1.1,1.5 \\
        --json docs/data/dask_sweep.json

Layouts, each sweep into a fresh folder (nothing reused), the Fig. 2(c) scene at nu = 0.499:
* ``local``: ``sweep.execute`` with ``--workers`` = the cores (each job on the cores free at its
  start: one a job here);
* ``dask_2x1_threads1``: a LocalCluster of one process a core, one Dask thread each, every run with
  run.threads = 1 (one core a run);
* ``dask_1x1_auto``: one Dask worker process with one thread, every run with run.threads = 'auto'
  (each run on every core, one after another);
* ``dask_2x1_auto``: one process a core and run.threads = 'auto': each run splits over every core
  while another does too (the oversubscription docs/commands.md warns of).

With ``--ladder 8,10,12`` it also runs ``gelparticles run fig2c --error-bar --resolution 8,10,12``
(nu = 0.499, run.threads = 1, V/Vc = 1.0) through the command line, once with ``--workers`` = the cores
and once with ``--scheduler`` on a LocalCluster of one process a core, each into a fresh folder:
the wall time of each and the F_m bar each gives.
"""
from __future__ import annotations

import argparse
import contextlib
import json
import sys
import tempfile
import time
from pathlib import Path


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--resolution", type=int, default=10)
    p.add_argument("--velocity-ratio", default="0.5,0.8,1.1,1.5")
    p.add_argument("--ladder", help="also time `run --error-bar` on these rungs, locally and on Dask")
    p.add_argument("--repeats", type=int, default=1, help="time each layout this many times (the min is wall_s)")
    p.add_argument("--json", required=True)
    a = p.parse_args(argv)
    from dask.distributed import Client, LocalCluster

    from gelparticles import sweep
    from gelparticles.shipped import resolve
    from gelparticles.threads import available_cores

    cores = len(available_cores())
    text = Path(resolve("fig2c")).read_text()
    points = sweep.grid([float(v) for v in a.velocity_ratio.split(",")])
    base = [f"lattice.resolution={a.resolution}", "ball.poissons_ratio=0.499"]
    out = {"resolution": a.resolution, "cores": cores, "velocities": [p_["velocity_nd"] for p_ in points], "layouts": []}
    layouts = [("local", None, "auto"), ("dask_2x1_threads1", cores, "1"), ("dask_1x1_auto", 1, "auto"),
               ("dask_2x1_auto", cores, "auto")]
    for name, nworkers, threads in layouts:
        sets = base + ([] if threads == "auto" else [f"run.threads={threads}"])
        walls = []
        for _ in range(a.repeats):
            with tempfile.TemporaryDirectory() as d:
                t0 = time.perf_counter()
                if nworkers is None:
                    rows = sweep.execute(text, points, Path(d), "dask", sets, workers=cores)
                else:
                    with LocalCluster(n_workers=nworkers, threads_per_worker=1, processes=True,
                                      dashboard_address=None) as cl, Client(cl) as client:
                        rows = sweep.execute(text, points, Path(d), "dask", sets, scheduler=client)
                walls.append(time.perf_counter() - t0)
        wall = min(walls)
        out["layouts"].append({"layout": name, "dask_workers": nworkers, "run_threads": threads, "wall_s": wall,
                               "walls_s": walls, "status": [r["status"] for r in rows],
                               "peak_force_nd": [r["peak_force_nd"] for r in rows]})
        print(name, f"{wall:.1f} s (min of {len(walls)})", flush=True)
    ref = out["layouts"][0]["peak_force_nd"]
    for lay in out["layouts"]:
        lay["wall_ratio_to_local"] = lay["wall_s"] / out["layouts"][0]["wall_s"]
        lay["largest_peak_force_change_to_local"] = max(abs(x / y - 1) for x, y in zip(lay["peak_force_nd"], ref))
    if a.ladder:
        out["ladder"] = ladder_layouts(a.ladder, cores, a.repeats)
    out["command"] = " ".join(["python studies/dask_sweep.py", *(argv if argv is not None else sys.argv[1:])])
    Path(a.json).write_text(json.dumps(out, indent=1) + "\n")
    return 0


def ladder_layouts(rungs: str, cores: int, repeats: int = 1) -> dict:
    """``run --error-bar`` on ``rungs`` through the command line, local processes against a local
    Dask cluster of one process a core (run.threads = 1 in both)."""
    import subprocess
    from dask.distributed import LocalCluster
    cmd = [sys.executable, "-P", "-m", "gelparticles.cli", "run", "fig2c", "--error-bar", "--resolution", rungs,
           "--set", "ball.poissons_ratio=0.499", "--set", "impact.velocity_ratio=1.0", "--set", "run.threads=1",
           "--json"]
    res = {"rungs": [int(r) for r in rungs.split(",")], "velocity_nd": 1.0, "command": "gelparticles " + " ".join(cmd[4:]),
           "layouts": []}
    for name in ("local", "dask"):
        walls = []
        for _ in range(repeats):
            cluster = (LocalCluster(n_workers=cores, threads_per_worker=1, processes=True, dashboard_address=None)
                       if name == "dask" else contextlib.nullcontext())
            with tempfile.TemporaryDirectory() as d, cluster as cl:
                where = ["--workers", str(cores)] if cl is None else ["--scheduler", cl.scheduler_address]
                t0 = time.perf_counter()        # the cluster's start is not timed, its hand-over of each run is
                p = subprocess.run([*cmd, "--out", str(Path(d) / "fig2c.h5"), *where], capture_output=True, text=True)
                walls.append(time.perf_counter() - t0)
            if p.returncode != 0:
                raise SystemExit(f"{name}: {p.stderr.strip().splitlines()[-1]}")
        fm = json.loads(p.stdout)["error_bar"]["peak_force_nd"]
        res["layouts"].append({"layout": name, "wall_s": min(walls), "walls_s": walls, "peak_force_nd": fm["value"],
                               "peak_force_uncertainty_nd": fm["uncertainty"]})
        print(name, f"run --error-bar {min(walls):.1f} s", flush=True)
    return res


if __name__ == "__main__":
    sys.exit(main())
