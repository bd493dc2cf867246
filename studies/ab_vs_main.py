"""Old main against the working tree on the same runs, side by side: F(t) compared bit for bit and
the wall time of whole runs (build included, caches warm, the min and median of 3).

    python studies/ab_vs_main.py --base 73cee82 --json docs/data/ab_vs_main.json

The base commit is unpacked under a temporary folder (its kernels/ and scenes/ laid in as
gelparticles.kernels and gelparticles.scenes, as the install lays them) and imported from there in
a child process; the working tree's package is the installed one. Runs: the Fig. 2(c) scene at
V/Vc = 1.0 and 1.5, resolution 12, nu = 0.499, a 0.33 tau_c window.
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
for v in (1.0, 1.5):
    sc = Scene.from_toml(sys.argv[2]).with_overrides([f"impact.velocity_ratio={v}", "lattice.resolution=12",
                                                      "analysis.smoothing=0.33", "ball.poissons_ratio=0.499"])
    simulate(sc)
    walls = []
    for _ in range(3):
        t0 = time.perf_counter(); r = simulate(sc); walls.append(time.perf_counter() - t0)
    np.save(f"{sys.argv[3]}_{v}.npy", np.stack([r.t, r.force]))
    out[str(v)] = {"peak_force_nd": r.summary()["peak_force_nd"], "steps": len(r.t), "wall_min_s": min(walls),
                   "wall_median_s": sorted(walls)[1]}
print("AB" + json.dumps(out))
'''


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--base", default="73cee82")
    p.add_argument("--json", required=True)
    a = p.parse_args(argv)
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
        for name, path in (("base", str(pkg)), ("tree", "")):
            r = subprocess.run([sys.executable, "-P", "-c", CHILD, path, scene, str(tmp / name)],
                               capture_output=True, text=True, check=True)
            res[name] = json.loads(next(ln for ln in r.stdout.splitlines() if ln.startswith("AB"))[2:])
        rows = []
        for v in res["base"]:
            fa, fb = np.load(tmp / f"base_{v}.npy"), np.load(tmp / f"tree_{v}.npy")
            same = fa.shape == fb.shape and bool(np.array_equal(fa, fb))
            rows.append({"velocity_nd": float(v), "base": res["base"][v], "tree": res["tree"][v],
                         "force_bit_identical": same,
                         "wall_ratio_base_over_tree": res["base"][v]["wall_min_s"] / res["tree"][v]["wall_min_s"]})
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    Path(a.json).write_text(json.dumps({"command": f"python studies/ab_vs_main.py --base {a.base} --json {a.json}",
                                        "base": a.base, "rows": rows}, indent=1) + "\n")
    print(json.dumps(rows))
    return 0


if __name__ == "__main__":
    sys.exit(main())
