"""Old main against the working tree on the same runs, side by side: F(t) compared bit for bit and
in L2, and the wall time of whole runs (build included, caches warm, the min and median of 3).

    python studies/ab_vs_main.py --base 73cee82 --json docs/data/ab_vs_main.json
    python studies/ab_vs_main.py --base 73cee82 --resolution 16 --velocities 1.0 --threads 1,2 \
        --json docs/data/ab_vs_main_res16.json

The base commit is unpacked under a temporary folder (its kernels/ and scenes/ laid in as
gelparticles.kernels and gelparticles.scenes, as the install lays them) and imported from there in
a child process; the working tree's package is the installed one, once for each --threads count
(run.threads; the base has one thread). Runs: the Fig. 2(c) scene at the given V/Vc, resolution and
nu = 0.499, a 0.33 tau_c window. L2: gelparticles.analysis.relative_l2 of the tree's F/Fc against
the base's, raw and smoothed (the 0.33 tau_c window), on s = t/tau_c from first contact.
"""
from __future__ import annotations

import argparse
import json
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
CHILD = r'''
import sys, time, json, numpy as np
if sys.argv[1]:
    sys.path.insert(0, sys.argv[1])
import warp as wp
wp.config.quiet = True
from gelparticles.scene import Scene
from gelparticles.runner import simulate
out = {}
res, vels, threads, reps = int(sys.argv[4]), [float(v) for v in sys.argv[5].split(",")], sys.argv[6], int(sys.argv[7])
for v in vels:
    sets = [f"impact.velocity_ratio={v}", f"lattice.resolution={res}", "analysis.smoothing=0.33",
            "ball.poissons_ratio=0.499"] + ([f"run.threads={threads}"] if threads else [])
    sc = Scene.from_toml(sys.argv[2]).with_overrides(sets)
    simulate(sc)
    walls = []
    for _ in range(reps):
        t0 = time.perf_counter(); r = simulate(sc); walls.append(time.perf_counter() - t0)
    s_raw = r.t / sc.scales.time
    s_sm, f_sm = r.smoothed_nd()
    np.save(f"{sys.argv[3]}_{v}.npy", np.stack([r.t, r.force]))
    np.save(f"{sys.argv[3]}_{v}_nd.npy", np.stack([s_raw, r.force / sc.scales.force]))
    np.save(f"{sys.argv[3]}_{v}_sm.npy", np.stack([s_sm, f_sm]))
    out[str(v)] = {"peak_force_nd": r.summary()["peak_force_nd"], "steps": len(r.t), "wall_min_s": min(walls),
                   "wall_median_s": sorted(walls)[len(walls) // 2], "walls_s": walls}
print("AB" + json.dumps(out))
'''


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--base", default="73cee82")
    p.add_argument("--json", required=True)
    p.add_argument("--resolution", type=int, default=12)
    p.add_argument("--velocities", default="1.0,1.5", help="V/Vc, comma-separated")
    p.add_argument("--threads", default="", help="run.threads of the tree's runs, comma-separated (default: "
                                                  "the tree's default, one run set)")
    p.add_argument("--repeats", type=int, default=3)
    a = p.parse_args(argv)
    from gelparticles.analysis import relative_l2
    import numpy as np
    tmp = Path(tempfile.mkdtemp())
    try:
        src = tmp / "src"
        src.mkdir()
        tar = subprocess.run(["git", "archive", a.base], cwd=ROOT, capture_output=True, check=True).stdout
        subprocess.run(["tar", "-x", "-C", str(src)], input=tar, check=True)
        pkg = tmp / "pkg"
        shutil.copytree(src / "gelparticles", pkg / "gelparticles")
        shutil.copytree(src / "kernels", pkg / "gelparticles" / "kernels")
        shutil.copytree(src / "scenes", pkg / "gelparticles" / "scenes")
        scene = str(ROOT / "scenes" / "fig2c_A10B4_3.0ms.toml")
        res = {}
        runs = [("base", str(pkg), "")] + [(f"tree{t}", "", t) for t in (a.threads.split(",") if a.threads else [""])]
        for name, path, threads in runs:
            r = subprocess.run([sys.executable, "-P", "-c", CHILD, path, scene, str(tmp / name), str(a.resolution),
                                a.velocities, threads, str(a.repeats)], capture_output=True, text=True, check=True)
            res[name] = json.loads(next(ln for ln in r.stdout.splitlines() if ln.startswith("AB"))[2:])
            print(name, json.dumps(res[name]), flush=True)
        rows = []
        for v in res["base"]:
            row = {"velocity_nd": float(v), "base": res["base"][v]}
            for name, _, threads in runs[1:]:
                fa, fb = np.load(tmp / f"base_{v}.npy"), np.load(tmp / f"{name}_{v}.npy")
                same = fa.shape == fb.shape and bool(np.array_equal(fa, fb))
                l2 = {}
                for kind in ("nd", "sm"):
                    ra, rb = np.load(tmp / f"base_{v}_{kind}.npy"), np.load(tmp / f"{name}_{v}_{kind}.npy")
                    l2[kind] = relative_l2(ra[0], ra[1], rb[0], rb[1])
                tree = dict(res[name][v], threads=threads or "default", force_bit_identical=same,
                            raw_force_l2_to_base=l2["nd"], smoothed_force_l2_to_base=l2["sm"],
                            peak_force_rel_to_base=res[name][v]["peak_force_nd"] / res["base"][v]["peak_force_nd"] - 1,
                            wall_ratio_tree_over_base=res[name][v]["wall_min_s"] / res["base"][v]["wall_min_s"])
                row.setdefault("tree", []).append(tree)
            rows.append(row)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    cmd = " ".join(["python studies/ab_vs_main.py", *(argv if argv is not None else sys.argv[1:])])
    Path(a.json).write_text(json.dumps({"command": cmd, "base": a.base, "resolution": a.resolution, "rows": rows},
                                       indent=1) + "\n")
    print(json.dumps(rows))
    return 0


if __name__ == "__main__":
    sys.exit(main())
