"""One bounded round of contact candidates against the continuum references, at the first peak.

    python studies/pancake_round.py --workers 2 --json docs/data/pancake_round.json

A10B4, frictionless, nu = 0.499 set explicitly, 0.33 tau_c window. Grounds: the barrier
(``ground.contact = "barrier"``), the constraint on the measured step bound (``ground.contact =
"constraint"``, ``run.step_bound = "measured"``), the constraint on the global bound (the package
default) and the reconstructed-surface contact (studies/variants.py surface-patch) at resolutions
12, 16 and 24, V/Vc = 0.8 and 1.0; ``--grounds`` picks some of them (the others' rows are kept
from the file). References: the linear FE on 32
cells (studies/axisym_fe.py; at 0.8 its whole curve, at 1.0 its first peak, 3.575 Fc,
docs/data/fe_first_peak.json, mesh-converged to 0.3 %). Rows: F_m (first peak) and its error
against the reference, the L2 of the smoothed F(t) against the FE curve (0.8), the raw ripple
(rms of the 0.05 against the 0.5 tau_c window, 0.2 < s < 2), energy error, the energy the ground
took, impulse against M (V_in + V_out), steps, wall time. Every run is one process; rows are
written as they finish.
"""
from __future__ import annotations

import argparse
import json
import subprocess
import sys
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
SCENE = HERE.parent / "scenes" / "fig2c_A10B4_3.0ms.toml"
OUT = HERE.parent / "out" / "pancake_round"
BASE = ["ball.poissons_ratio=0.499", "analysis.smoothing=0.33"]
GROUNDS = {
    "barrier": ("curve", ['ground.contact="barrier"']),
    "constraint, measured bound": ("curve", ['ground.contact="constraint"', 'run.step_bound="measured"']),
    "constraint (default)": ("curve", []),
    "surface patch": ("surface-patch", []),
}
#: first peak of the FE reference on 32 cells at V/Vc = 1.0 (docs/data/fe_first_peak.json)
FE_FIRST_PEAK = {1.0: 3.575}


def job(args):
    kind, v, res, extra, out = args
    sets = [x for s in BASE + extra + [f"impact.velocity_ratio={v}", f"lattice.resolution={res}"] for x in ("--set", s)]
    if kind == "fe":
        cmd = [sys.executable, str(HERE / "axisym_fe.py"), "--velocity-ratio", str(v), "--cells", str(res),
               "--duration", "4", "--out", out]
    elif kind == "curve":
        cmd = [sys.executable, str(HERE / "curve.py"), str(SCENE), out, *sets]
    else:
        cmd = [sys.executable, str(HERE / "variants.py"), kind, str(SCENE), out, *sets]
    p = subprocess.run(cmd, capture_output=True, text=True)
    return args, p.returncode, p.stderr[-500:]


def row(name, v, res, path, fe_curve):
    from gelparticles import analysis

    d = np.load(path)
    summ = json.loads(str(d["summary"]))
    s, f = d["s"], d["f"]
    first = summ["peak_forces_nd"][0] if summ.get("peak_forces_nd") else float(np.max(f))
    ref = FE_FIRST_PEAK.get(v)
    out = {"ground": name, "velocity_nd": v, "resolution": res, "first_peak_force_nd": first,
           "n_peaks": summ.get("n_peaks"), "energy_error": summ.get("energy_error"),
           "energy_dissipated_fraction": summ.get("energy_dissipated_fraction", 0.0),
           "impulse_nd": summ.get("impulse_nd"), "restitution": summ.get("restitution"),
           "steps": summ.get("steps"), "wall_s": summ.get("wall_time_s"), "status": summ.get("status")}
    if "s_raw" in d:
        out["ripple_rms"] = float(analysis.ripple_rms(d["s_raw"], d["f_raw"]))
    if fe_curve is not None:
        fs, ff = fe_curve
        ref = float(ff[np.argmax(ff)]) if ref is None else ref
        out["l2_to_fe"] = float(analysis.relative_l2(fs, ff, s, f))
    if ref is not None:
        out["reference_first_peak_nd"] = ref
        out["first_peak_error"] = first / ref - 1.0
    return out


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--velocity-ratio", default="0.8,1.0")
    p.add_argument("--resolution", default="12,16,24")
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--grounds", default=",".join(GROUNDS), help="which grounds to run (comma-separated names)")
    p.add_argument("--json", required=True)
    a = p.parse_args(argv)
    OUT.mkdir(parents=True, exist_ok=True)
    chosen = [g.strip() for g in a.grounds.split(",")]
    unknown = [g for g in chosen if g not in GROUNDS]
    if unknown:
        p.error(f"--grounds: unknown {unknown}; choose from {list(GROUNDS)}")
    kept = []
    if Path(a.json).exists():
        kept = [r for r in json.loads(Path(a.json).read_text())["rows"] if r["ground"] not in chosen]
    vs = [float(x) for x in a.velocity_ratio.split(",")]
    rs = [int(x) for x in a.resolution.split(",")]
    jobs = []
    if 0.8 in vs and not (OUT / "fe_v0.8_n32.npz").exists():
        jobs.append(("fe", 0.8, 32, [], str(OUT / "fe_v0.8_n32.npz")))
    for name, (kind, extra) in GROUNDS.items():
        if name not in chosen:
            continue
        for v in vs:
            for r in rs:
                tag = name.replace(",", "").replace("(", "").replace(")", "").replace(" ", "-")
                jobs.append((kind, v, r, extra, str(OUT / f"{tag}_v{v}_r{r}.npz")))
    jobs.sort(key=lambda j: -j[2])          # the long runs first
    names = {j[4]: n for n, (k, e) in GROUNDS.items() for j in jobs if j[0] == k and j[3] == e}
    done = {}
    rows = []
    with ProcessPoolExecutor(a.workers) as ex:
        futs = [ex.submit(job, j) for j in jobs]
        for fut in as_completed(futs):
            (kind, v, r, extra, out), rc, err = fut.result()
            print(f"{kind} v={v} res={r}: rc {rc}" + (f" {err}" if rc else ""), flush=True)
            done[out] = rc == 0
            fe_path = OUT / "fe_v0.8_n32.npz"
            rows = list(kept)
            fe_curve = None
            if fe_path.exists():
                d = np.load(fe_path)
                fe_curve = (d["s"], d["f"])
            for j in jobs:
                if j[0] != "fe" and done.get(j[4]):
                    rows.append(row(names[j[4]], j[1], j[2], j[4], fe_curve if j[1] == 0.8 else None))
            rows.sort(key=lambda r: (r["velocity_nd"], r["ground"], r["resolution"]))
            fe = None
            if fe_curve is not None:
                fe = {"velocity_nd": 0.8, "cells": 32, **json.loads(str(np.load(fe_path)["summary"]))}
            Path(a.json).write_text(json.dumps({"command": f"python studies/pancake_round.py --workers 2 --json {a.json} "
                                                           "(every ground; --grounds NAME re-runs those, keeping "
                                                           "the others' rows)",
                                                "fe_reference_v0.8": fe, "rows": rows}, indent=1))


if __name__ == "__main__":
    main()
