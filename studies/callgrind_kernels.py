"""Instruction counts per kernel of the neo-Hookean force, from valgrind's callgrind.

    python studies/callgrind_kernels.py --resolution 10 --launches 200 --json docs/data/callgrind_kernels.json
    python studies/callgrind_kernels.py --step --resolution 10 --launches 200 --json docs/data/callgrind_kernels.json

warp runs its CPU kernels as code that LLVM compiles into the process at load time, and callgrind
attributes that code to anonymous addresses, not to kernel names. So each kernel is counted by
difference: the same process (``--worker``: build the scene, compute the forces once, then launch
one kernel ``--launches`` times) is run under callgrind with N launches and with none (one
baseline per bond loop); the difference of the total instruction counts over N is the count per
launch, start-up, JIT link and interpreter cancelling. The remaining Python of the launch loop (a few thousand instructions a
launch) is included; it is under 0.1 % of a launch here.

Kernels: the pair loop (run.bond_loop = "pairs": nh_shape_pairs, nh_stress, nh_force_pairs) and the
gather loop (nh_deformation, nh_force), on the default ball (shells) of the given resolution,
float32, one core. Needs valgrind on PATH. Each callgrind run takes minutes (the start-up runs
under valgrind); ``--workers`` runs them in parallel.
"""
from __future__ import annotations

import argparse
import json
import os
import re
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

KERNELS = {"pairs": ["nh_shape_pairs", "nh_stress", "nh_force_pairs"], "gather": ["nh_deformation", "nh_force"]}


def worker(a):
    import warp as wp

    from gelparticles.build import build
    from gelparticles.scene import Scene
    from gelparticles.stepper import Stepper

    loop = "gather" if a.kernel in KERNELS["gather"] else "pairs"
    sc = Scene.from_dict({"name": "cg", "ball": {"gel": "A10B4"}, "impact": {"velocity_ratio": 0.8},
                          "lattice": {"resolution": a.resolution}, "run": {"bond_loop": loop}})
    sim = build(sc)
    stepper = Stepper(sim)            # the forces once: every buffer holds a real state
    stepper.step(0, 0)                # and one step, in every run, baseline included: its first call
    # loads the modules of the step's other kernels (kicks, clock, stiffening), a JIT link that would
    # otherwise be counted in the --step run
    m, t, x = sim.model, sim.elastic, sim.state
    S, n, d = m.scalar, m.count, m.device
    launches = {
        "nh_shape_pairs": lambda: wp.launch(t.k.nh_shape_pairs, n, device=d,
                                            inputs=[0, x.x, m.X, m.hoffsets, m.hnbrs, m.hw, m.vol], outputs=[t.S]),
        "nh_stress": lambda: wp.launch(t.k.nh_stress, n, device=d,
                                       inputs=[0, t.S, t.S_none, m.Kinv, S(t.mu), S(t.lam_p), S(t.a_rest), S(t.c_s), S(t.inv_jm)],
                                       outputs=[t.F, t.B, t.psi, t.J]),
        "nh_force_pairs": lambda: wp.launch(t.k.nh_force_pairs, n, device=d,
                                            inputs=[0, x.x, m.X, m.hoffsets, m.hnbrs, m.hw, m.vol, t.B, S(t.c_s)],
                                            outputs=[x.f]),
        "nh_deformation": lambda: wp.launch(t.k.nh_deformation, n, device=d,
                                            inputs=[0, x.x, m.X, m.offsets, m.nbrs, m.wvol, m.Kinv, S(t.mu), S(t.lam_p),
                                                    S(t.a_rest), S(t.c_s), S(t.inv_jm)], outputs=[t.F, t.B, t.psi, t.J]),
        "nh_force": lambda: wp.launch(t.k.nh_force, n, device=d,
                                      inputs=[0, x.x, m.X, m.offsets, m.nbrs, m.wvol, m.vol, t.B, S(t.c_s)],
                                      outputs=[x.f]),
    }
    if a.kernel == "step":            # a whole step: every term, the stiffening every 4 steps
        for i in range(1, a.launches + 1):
            stepper.step(i % 256, i)
    else:
        go = launches[a.kernel]
        for _ in range(a.launches):
            go()
    wp.synchronize()
    bonds = int(m.hnbrs.shape[0])
    print(json.dumps({"particles": n, "bonds": bonds}))
    return 0


def total_ir(path: Path) -> int:
    text = path.read_text(errors="replace")
    m = re.search(r"^summary:\s*(\d+)", text, re.M) or re.search(r"^totals:\s*(\d+)", text, re.M)
    if not m:
        raise RuntimeError(f"no instruction total in {path}")
    return int(m.group(1))


def counted(kernel, launches, resolution, tmp, tag=""):
    out = Path(tmp) / f"cg.{kernel}.{launches}{tag}.out"
    cmd = ["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}", sys.executable, "-P", __file__, "--worker",
           "--kernel", kernel, "--launches", str(launches), "--resolution", str(resolution)]
    # the same path in every run: a fixed hash seed, and one BLAS / OpenMP thread (idle worker threads
    # spin, and under valgrind their spinning is counted as instructions)
    env = dict(os.environ, PYTHONHASHSEED="0", OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1", MKL_NUM_THREADS="1")
    p = subprocess.run(cmd, capture_output=True, text=True, env=env)
    if p.returncode != 0:
        raise RuntimeError(f"{kernel}: {p.stderr.strip().splitlines()[-1:]}")
    info = json.loads([line for line in p.stdout.splitlines() if line.startswith("{")][-1])
    return total_ir(out), info


def count_step(a):
    """A whole step (Stepper.step) against the pair loop's baseline; the step's instructions outside
    the force kernels are what the other terms, the stiffening, the step control and the Python
    launches take."""
    k0 = KERNELS["pairs"][0]
    with tempfile.TemporaryDirectory() as tmp, ThreadPoolExecutor(max_workers=a.workers) as ex:
        (ir0, info), (ir1, _) = ex.map(lambda j: counted(j[0], j[1], a.resolution, tmp), [(k0, 0), ("step", a.launches)])
    per = (ir1 - ir0) / a.launches
    d = json.loads(Path(a.json).read_text()) if a.json and Path(a.json).exists() else {"rows": []}
    force = next((r["instructions_per_launch"] for r in d["rows"] if r["bond_loop"] == "pairs" and r["kernel"].startswith("force")),
                 None)
    row = {"bond_loop": "pairs", "kernel": "whole step", "instructions_per_launch": per,
           "instructions_per_particle": per / info["particles"], "instructions_per_bond": per / info["bonds"],
           "particles": info["particles"], "bonds": info["bonds"],
           "force_share": force / per if force else None}
    print(f"a whole step: {per:.4g} instructions" + (f"; the force kernels are {100 * force / per:.1f} % of it" if force else ""))
    if a.json:
        d["rows"] = [r for r in d["rows"] if r["kernel"] != "whole step"] + [row]
        Path(a.json).write_text(json.dumps(d, indent=1))
    return 0


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--resolution", type=int, default=10)
    p.add_argument("--launches", type=int, default=200)
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--json", default="")
    p.add_argument("--step", action="store_true",
                   help="count a whole velocity-Verlet step (Stepper.step, pair loop; not the observables) instead, against the same baseline, and add it "
                        "to the --json file's rows")
    p.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    p.add_argument("--kernel", default="nh_force_pairs", help=argparse.SUPPRESS)
    a = p.parse_args(argv)
    if a.worker:
        return worker(a)
    if a.step:
        return count_step(a)
    # one baseline (no launch) per bond loop: it builds the same scene and computes the same first
    # forces as the counted runs of that loop's kernels
    jobs = [(ks[0], 0, "") for ks in KERNELS.values()] + [(k, a.launches, "") for ks in KERNELS.values() for k in ks]
    jobs.append((KERNELS["pairs"][0], 0, ".repeat"))  # the baseline again: how repeatable the totals are
    with tempfile.TemporaryDirectory() as tmp, ThreadPoolExecutor(max_workers=a.workers) as ex:
        out = list(ex.map(lambda j: counted(j[0], j[1], a.resolution, tmp, j[2]), jobs))
    res = {(k, nl): r for (k, nl, tag), r in zip(jobs, out) if not tag}
    noise = abs(out[-1][0] - res[(KERNELS["pairs"][0], 0)][0])
    rows = []
    for loop, ks in KERNELS.items():
        for k in ks:
            (ir0, info), (ir1, _) = res[(ks[0], 0)], res[(k, a.launches)]
            per = (ir1 - ir0) / a.launches
            rows.append({"bond_loop": loop, "kernel": k, "instructions_per_launch": per,
                         "instructions_per_particle": per / info["particles"],
                         "instructions_per_bond": per / info["bonds"], "particles": info["particles"],
                         "bonds": info["bonds"]})
    for loop in KERNELS:
        tot = sum(r["instructions_per_launch"] for r in rows if r["bond_loop"] == loop)
        rows.append({"bond_loop": loop, "kernel": "force (all of the loop's kernels)", "instructions_per_launch": tot,
                     "instructions_per_particle": tot / rows[0]["particles"], "instructions_per_bond": tot / rows[0]["bonds"],
                     "particles": rows[0]["particles"], "bonds": rows[0]["bonds"]})
    print("| bond loop | kernel | instructions per launch | per particle | per bond (unordered pair) |")
    print("|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['bond_loop']} | {r['kernel']} | {r['instructions_per_launch']:.4g} | "
              f"{r['instructions_per_particle']:.4g} | {r['instructions_per_bond']:.4g} |")
    print(f"baseline repeated: the totals differ by {noise} instructions "
          f"({noise / a.launches:.3g} a launch, {noise / res[(KERNELS['pairs'][0], 0)][0]:.2g} of the total)")
    if a.json:
        Path(a.json).write_text(json.dumps({"resolution": a.resolution, "launches": a.launches,
                                            "baseline_repeat_difference": noise, "rows": rows}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
