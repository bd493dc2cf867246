"""Does the default ladder's F_m bar hold the continuum? `run --error-bar` at several speeds.

    python studies/ladder_study.py --velocity-ratio 0.26,0.8,1.0,1.5,2.56 --ladder 12,16,20 \
        --workers 2 --json docs/data/ladder_study.json

A10B4 (the Fig. 2(c) scene's gel, 0.33 tau_c window, nu = 0.499 as the references), defaults
otherwise. For each speed: `gelparticles run ... --error-bar --resolution LADDER --workers N
--json` (one command, its wall time measured around it; its run files under out/ladder_study/),
the F_m bar (finest value +- U, trend, observed order) and, where a continuum reference exists, the
reference and whether the bar holds it. References (docs/data): the linear FE on 32 cells, F_m at
V/Vc = 0.26 (variants_v0.26.json, row "FE reference") and 0.8 (pancake_round.json,
fe_reference_v0.8); its first peak at 1.0 (fe_first_peak.json, 32 cells), which is F_m there (one
peak). None at 1.5 and 2.56 (docs/convergence.md, "The pancake"). Rows are written as they finish;
a second call reuses the ladder's run files.
"""
from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
SCENE = ROOT / "scenes" / "fig2c_A10B4_3.0ms.toml"
OUT = ROOT / "out" / "ladder_study"
BASE = ["ball.poissons_ratio=0.499", "analysis.smoothing=0.33"]


def references() -> dict:
    """{V/Vc: (F_m [Fc], where it comes from)} from the committed reference files."""
    d = ROOT / "docs" / "data"
    out = {}
    var = json.loads((d / "variants_v0.26.json").read_text())
    fe = next(r for r in var["rows"] if r["variant"] == "FE reference")
    out[0.26] = (fe["f_max_nd"], f"linear FE, {fe['change']} (variants_v0.26.json)")
    pr = json.loads((d / "pancake_round.json").read_text())["fe_reference_v0.8"]
    out[0.8] = (pr["peak_force_nd"], f"linear FE, {pr['cells']} cells (pancake_round.json)")
    fp = json.loads((d / "fe_first_peak.json").read_text())["rows"]
    r = max((r for r in fp if r["velocity_ratio"] == 1.0), key=lambda r: r["cells"])
    out[1.0] = (r["first_peak_force_nd"], f"linear FE first peak, {r['cells']} cells (fe_first_peak.json)")
    return out


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--velocity-ratio", default="0.26,0.8,1.0,1.5,2.56")
    p.add_argument("--ladder", default="12,16,20")
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--json", required=True)
    a = p.parse_args(argv)
    refs = references()
    OUT.mkdir(parents=True, exist_ok=True)
    path = Path(a.json)
    lad = [int(r) for r in a.ladder.split(",")]
    # rows of other ladders (or speeds) already in the file are kept
    rows = [r for r in (json.loads(path.read_text())["rows"] if path.exists() else [])
            if r.get("ladder") != lad or r["velocity_nd"] not in [float(x) for x in a.velocity_ratio.split(",")]]
    for v in [float(x) for x in a.velocity_ratio.split(",")]:
        sets = [x for s in BASE + [f"impact.velocity_ratio={v}"] for x in ("--set", s)]
        tag = f"v{v:g}_l{a.ladder.replace(',', '-')}"
        cmd = [sys.executable, "-m", "gelparticles.cli", "run", str(SCENE), *sets, "--error-bar",
               "--resolution", a.ladder, "--workers", str(a.workers), "--out", str(OUT / f"{tag}.h5"), "--json"]
        t0 = time.perf_counter()
        pr = subprocess.run(cmd, capture_output=True, text=True)
        wall = time.perf_counter() - t0
        if pr.returncode != 0:
            rows.append({"velocity_nd": v, "ladder": lad, "error": pr.stderr.strip()[-400:]})
        else:
            d = json.loads(pr.stdout)
            b = d["error_bar"]["peak_force_nd"]
            row = {"velocity_nd": v, "ladder": lad, "wall_s": wall,
                   "reused": all(r.get("reused") for r in d["runs"]),
                   "peak_force_nd": b["value"], "uncertainty_nd": b["uncertainty"],
                   "uncertainty_fraction": b["uncertainty"] / abs(b["value"]), "extrapolated_nd": b["extrapolated"],
                   "trend": b["trend"], "observed_order": b["observed_order"],
                   "values_by_resolution": {int(r["resolution"]): r["peak_force_nd"] for r in d["runs"]},
                   "wall_by_resolution": {int(r["resolution"]): r["wall_time_s"] for r in d["runs"]},
                   "n_peaks_by_resolution": d["n_peaks_by_resolution"], "reliability": d["reliability"]}
            ref = refs.get(round(v, 6))
            if ref:
                row.update({"reference_nd": ref[0], "reference": ref[1],
                            "holds_reference": abs(ref[0] - b["value"]) <= b["uncertainty"],
                            "finest_error": b["value"] / ref[0] - 1.0})
            rows.append(row)
        print(json.dumps(rows[-1]), flush=True)
        rows.sort(key=lambda r: (r["ladder"], r["velocity_nd"]))
        path.write_text(json.dumps({"command": "python studies/ladder_study.py --velocity-ratio V,... --ladder L "
                                               f"--workers {a.workers} --json {a.json} (once per ladder)",
                                    "rows": rows}, indent=1))


if __name__ == "__main__":
    main()
