"""Time to the first peak with its error bar: `run --error-bar --until first-peak` at V/Vc = 1.5
(the Fig. 2(c) scene's gel, 0.33 tau_c window, defaults), against a reference run at a finer
resolution on the same settings, also stopped at its first peak.

    python studies/first_peak_answer.py --ladder 16,20,24 --replicas 2 --workers 2 --reference 32 \\
        --json docs/data/first_peak_answer_v1.5.json

The whole command is timed (wall clock, every run afresh in a new folder); the reference is run
first (or read back from its file) and timed on its own.
"""
from __future__ import annotations

import argparse
import json
import shutil
import subprocess
import sys
import time
from pathlib import Path

SCENE = "scenes/fig2c_A10B4_3.0ms.toml"


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--velocity-ratio", type=float, default=1.5)
    p.add_argument("--ladder", default="16,20,24")
    p.add_argument("--replicas", type=int, default=2)
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--reference", type=int, default=32)
    p.add_argument("--json", required=True)
    a = p.parse_args(argv)
    sets = ["--set", f"impact.velocity_ratio={a.velocity_ratio}", "--set", "analysis.smoothing=0.33"]
    out = Path("out/first_peak_answer")
    ref_file = out / f"reference_res{a.reference}.h5"
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    r = subprocess.run(["gelparticles", "run", SCENE, *sets, "--set", f"lattice.resolution={a.reference}",
                        "--until", "first-peak", "--out", str(ref_file), "--overwrite", "--json"],
                       capture_output=True, text=True, check=True)
    ref = json.loads(r.stdout)
    ref_wall = time.perf_counter() - t0
    lad = out / "ladder"
    shutil.rmtree(lad.parent / "ladder_ladder", ignore_errors=True)
    t0 = time.perf_counter()
    r = subprocess.run(["gelparticles", "run", SCENE, *sets, "--error-bar", "--resolution", a.ladder,
                        "--replicas", str(a.replicas), "--until", "first-peak", "--workers", str(a.workers),
                        "--out", str(lad) + ".h5", "--json"], capture_output=True, text=True, check=True)
    wall = time.perf_counter() - t0
    d = json.loads(r.stdout)
    b = d["error_bar"]["first_peak_force_nd"]
    fp_ref = ref["first_peak_force_nd"]
    res = {"command": "python studies/first_peak_answer.py " + " ".join(argv or sys.argv[1:]),
           "velocity_nd": a.velocity_ratio, "ladder": [int(x) for x in a.ladder.split(",")], "replicas": a.replicas,
           "workers": a.workers, "wall_s": wall, "first_peak_force_nd": b["value"], "uncertainty": b["uncertainty"],
           "uncertainty_fraction": b["uncertainty"] / b["value"], "fit": b["fit"], "trend": b["trend"],
           "observed_order": b["observed_order"], "reliability": d["reliability"],
           "reliability_note": d["reliability_note"],
           "replica_values": b.get("replica_values"),
           "reference": {"resolution": a.reference, "first_peak_force_nd": fp_ref, "wall_s": ref_wall,
                         "steps": ref["steps"], "particles": ref["particles"], "reliability": ref["reliability"]},
           "holds_reference": abs(b["value"] - fp_ref) <= b["uncertainty"],
           "runs": [{k: x.get(k) for k in ("resolution", "swept_seed", "first_peak_force_nd", "steps", "wall_time_s")}
                    for x in d["runs"]]}
    Path(a.json).write_text(json.dumps(res, indent=1) + "\n")
    print(json.dumps({k: v for k, v in res.items() if k not in ("runs", "replica_values")}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
