"""What the contact layer does to F(t): discretisation variants at one resolution, scored against
the continuum and against the finest particle run.

    python studies/axisym_fe.py --velocity-ratio 0.8 --cells 32 --out out/fe_v0.8_n32.npz
    python studies/curve.py scenes/fig2c_A10B4_3.0ms.toml out/p_v0.8_r24.npz --set impact.velocity_ratio=0.8 \\
        --set lattice.resolution=24 --set analysis.smoothing=0.33
    python studies/variants_study.py --fe out/fe_v0.8_n32.npz --ref out/p_v0.8_r24.npz \\
        --json docs/data/variants_v0.8.json

Each variant runs in its own process (studies/curve.py, or studies/variants.py for the point-set
and mass variants) at V/Vc = 0.8, resolution 12 (A10B4, frictionless, the package defaults
otherwise, 0.33 tau_c window, every curve on the clock of the undeformed sphere's touch-down).
Rows: relative L2 of the smoothed F(t) to the FE reference (total and over the windows
s < 0.3, 0.3-1, 1-2, 2-3, > 3), the mean signed error over 1 < s < 3, the time shift that brings
the curve closest to the FE reference and the L2 after it, the L2 to the finest particle run, the
5 % rule's peak count, restitution, energy error, steps and wall time, and the impulse lead: the
largest excess of the cumulative impulse int F ds over the FE reference's for s <= 1, as a fraction
of the whole impulse (how much momentum the contact layer takes out too early).
"""
from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
SCENE = HERE.parent / "scenes" / "fig2c_A10B4_3.0ms.toml"
WINDOWS = [(-1.0, 0.3), (0.3, 1.0), (1.0, 2.0), (2.0, 3.0), (3.0, 99.0)]

#: (name, what it changes, runner, runner flags, scene overrides)
VARIANTS = [
    ("default", "barrier ground, shells, G auto", "curve", [], []),
    ("constraint", "ground.contact = constraint (inelastic landing)", "curve", [], ["ground.contact=constraint"]),
    ("soft ground", "ground.stiffness = 20 (E)", "curve", [], ["ground.stiffness=20"]),
    ("stiff ground", "ground.stiffness = 1000 (E)", "curve", [], ["ground.stiffness=1000"]),
    ("ramp 0.35", "ground.ramp = 0.35", "curve", [], ["ground.ramp=0.35"]),
    ("G 2", "material.stabilization = 2", "curve", [], ["material.stabilization=2"]),
    ("G 4", "material.stabilization = 4", "curve", [], ["material.stabilization=4"]),
    ("G 10", "material.stabilization = 10", "curve", [], ["material.stabilization=10"]),
    ("viscosity 0.2", "material.viscosity = 0.2 Pa s", "curve", [], ["material.viscosity=0.2"]),
    ("thin skin", "outer shell 0.5 h thick, ramp 0.25", "thin-skin", ["--skin", "0.5"], []),
    ("mass shift 0.5", "outer-shell mass x 0.5, moved inward", "mass-shift", ["--mass-fraction", "0.5"], []),
    ("mass shift 0.25", "outer-shell mass x 0.25, moved inward", "mass-shift", ["--mass-fraction", "0.25"], []),
    ("constraint + mass shift 0.25", "both", "mass-shift", ["--mass-fraction", "0.25"], ["ground.contact=constraint"]),
    ("spread contact 1.2", "barrier on the mean height of a 1.2 h surface patch", "spread-contact", ["--spread", "1.2"], []),
    ("spread contact 1.8", "barrier on the mean height of a 1.8 h surface patch", "spread-contact", ["--spread", "1.8"], []),
    ("bulk viscosity 0.3", "volumetric viscosity 0.3 rho c_d h", "bulk-viscosity", ["--coefficient", "0.3"], []),
    ("constraint + bulk viscosity 0.3", "both", "bulk-viscosity", ["--coefficient", "0.3"], ["ground.contact=constraint"]),
    ("constraint at 0.3 h", "constraint plane of the centres at 0.3 h (0.5 h in the package)", "constraint-height",
     ["--height", "0.3"], []),
    ("constraint held while descending", "a landed particle is held on the plane (pulled too) while the ball's momentum "
     "points down", "hold-contact", [], []),
]


def run(job):
    name, runner, flags, overrides, v, res, tmp = job
    out = Path(tmp) / (name.replace(" ", "_").replace("+", "") + ".npz")
    sets = [f"impact.velocity_ratio={v:g}", f"lattice.resolution={res}", "analysis.smoothing=0.33"] + overrides
    cmd = [sys.executable, str(HERE / "curve.py")] if runner == "curve" else [sys.executable, str(HERE / "variants.py"), runner]
    cmd += [str(SCENE), str(out)] + flags + [x for s in sets for x in ("--set", s)]
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0 or not out.exists():
        return name, None, (p.stderr or p.stdout).strip().splitlines()[-1:]
    d = np.load(out)
    return name, {k: d[k] for k in ("s", "f", "s_raw", "f_raw")} | {"summary": json.loads(str(d["summary"]))}, None


def impulse_lead(d, fe, until=1.0):
    """Largest lead of the cumulative impulse over the FE reference's for s <= until, as a fraction
    of the FE reference's whole impulse (M (1 + e) V): how much momentum the contact layer takes
    out too early."""
    from scipy.integrate import cumulative_trapezoid
    s = fe["s_raw"][fe["s_raw"] <= until]
    i_fe = cumulative_trapezoid(fe["f_raw"], fe["s_raw"], initial=0.0)        # int_0^s F ds' [Fc tau_c]
    mine = np.interp(s, d["s_raw"], cumulative_trapezoid(d["f_raw"], d["s_raw"], initial=0.0), left=0.0)
    return float(np.max(mine - i_fe[: len(s)]) / i_fe[-1])


def score(d, fe, ref):
    from gelparticles.analysis import best_time_shift, relative_l2
    s, fr = fe["s"], fe["f"]
    g = np.interp(s, d["s"], d["f"], left=0.0, right=0.0)
    den = np.trapezoid(fr**2, s)
    parts = [float(np.sqrt(np.trapezoid(np.where((s >= a) & (s < b), (g - fr) ** 2, 0.0), s) / den)) for a, b in WINDOWS]
    mid = (s > 1.0) & (s < 3.0)
    shift, l2_shifted = best_time_shift(s, fr, d["s"], d["f"])
    summ = d["summary"]
    return {"impulse_lead": impulse_lead(d, fe), "l2_to_fe": relative_l2(s, fr, d["s"], d["f"]), "l2_to_fe_windows": parts,
            "mean_error_1_3": float(np.mean((g - fr)[mid])), "time_shift_to_fe_nd": shift, "l2_to_fe_shifted": l2_shifted,
            "l2_to_ref": relative_l2(ref["s"], ref["f"], d["s"], d["f"]), "f_max_nd": float(np.max(d["f"])),
            "n_peaks": summ["n_peaks"], "classification": summ["classification"], "restitution": summ["restitution"],
            "energy_error": summ["energy_error"], "energy_dissipated_fraction": summ.get("energy_dissipated_fraction"),
            "steps": summ["steps"], "wall_s": summ["wall_time_s"],
            "particles": summ["particles"]}


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--fe", required=True, help="the FE reference .npz (studies/axisym_fe.py)")
    p.add_argument("--ref", required=True, help="the finest particle run .npz (studies/curve.py)")
    p.add_argument("--velocity-ratio", dest="velocity", type=float, default=0.8)
    p.add_argument("--resolution", type=int, default=12)
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--only", default="", help="comma-separated variant names: run only these, and replace or add "
                                                 "their rows in an existing --json file")
    p.add_argument("--json", required=True)
    a = p.parse_args(argv)
    only = [x.strip() for x in a.only.split(",") if x.strip()]
    unknown = [x for x in only if x not in [v[0] for v in VARIANTS]]
    if unknown:
        p.error(f"--only: unknown variant(s) {unknown}; known: {[v[0] for v in VARIANTS]}")
    fe, ref = np.load(a.fe), np.load(a.ref)
    fe_summary, ref_summary = json.loads(str(fe["summary"])), json.loads(str(ref["summary"]))
    rows = [{"variant": "FE reference", "change": f"{fe_summary.get('cells')} cells"} | score(
        {"s": fe["s"], "f": fe["f"], "s_raw": fe["s_raw"], "f_raw": fe["f_raw"], "summary": {"n_peaks": None, "classification": None, "steps": fe_summary["steps"],
                                                 "restitution": fe_summary["restitution"], "energy_error": fe_summary["energy_error"],
                                                 "wall_time_s": fe_summary["wall_s"], "particles": None}}, fe, ref)
            | {"time_shift_to_fe_nd": None, "l2_to_fe_shifted": None}]
    rows.append({"variant": "finest particle run", "change": f"resolution {ref_summary['resolution']}"} | score(
        {"s": ref["s"], "f": ref["f"], "s_raw": ref["s_raw"], "f_raw": ref["f_raw"], "summary": ref_summary}, fe, ref))
    with tempfile.TemporaryDirectory() as tmp, ThreadPoolExecutor(max_workers=a.workers) as ex:
        jobs = [(n, r, fl, ov, a.velocity, a.resolution, tmp) for n, _, r, fl, ov in VARIANTS if not only or n in only]
        for name, d, err in ex.map(run, jobs):
            change = next(c for n, c, *_ in VARIANTS if n == name)
            if d is None:
                rows.append({"variant": name, "change": change, "error": err})
                print(f"{name}: failed: {err}", file=sys.stderr)
                continue
            rows.append({"variant": name, "change": change} | score(d, fe, ref))
            r = rows[-1]
            print(f"{name:30s} L2 to FE {r['l2_to_fe']:.4f} (shift {r['time_shift_to_fe_nd']:+.3f} -> {r['l2_to_fe_shifted']:.4f})"
                  f"  to ref {r['l2_to_ref']:.4f}  e {r['restitution']:.3f}  energy {r['energy_error']:.1e}  steps {r['steps']}")
    report = {"scene": SCENE.name, "velocity_nd": a.velocity, "resolution": a.resolution, "smoothing_nd": 0.33,
              "fe_cells": fe_summary.get("cells"), "reference_resolution": ref_summary.get("resolution"),
              "windows_nd": WINDOWS, "rows": rows}
    old = Path(a.json)
    if only and old.exists():
        prev = json.loads(old.read_text())
        if (prev.get("velocity_nd"), prev.get("resolution")) == (a.velocity, a.resolution):
            mine = {r["variant"]: r for r in rows}
            kept = [mine.pop(r["variant"], r) for r in prev["rows"]]
            report["rows"] = kept + list(mine.values())
    Path(a.json).parent.mkdir(parents=True, exist_ok=True)
    Path(a.json).write_text(json.dumps(report, indent=1))


if __name__ == "__main__":
    sys.exit(main())
