"""Convergence of the particle F(t) to the continuum, and its independence of orientation and seed.

    python studies/continuum_study.py --velocity-ratio 0.26,0.8,1.5 --resolution 8,12,16,24 \
        --fe-cells 16,24 --orientations 8 --seeds 4 --workers 2 --json docs/data/continuum_study.json

For each V/Vc (A10B4, frictionless, the package defaults otherwise, 0.33 tau_c window): particle runs
at each resolution; the axisymmetric finite-element reference (studies/axisym_fe.py) at each cell
count where it runs through (V/Vc <= 1; in the pancake its mesh tangles); lattice.rotation turned to
``--orientations`` generic orientations and ``--seeds`` shell seeds at resolution 12. Every curve is
on one clock (s = 0 where the undeformed sphere would touch). Rows: relative L2 of the smoothed F(t)
to the finest FE run and to the finest particle run, F_m and its time, the peak count and class of
the 5 % rule, steps, wall time, energy error, restitution; and the worst / median L2 to the mean of
the orientation and seed sets.
"""
from __future__ import annotations

import argparse
import json
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
SCENE = Path(__file__).resolve().parent.parent / "scenes" / "fig2c_A10B4_3.0ms.toml"
ROTATIONS = [[0.0, 0.0, 0.0], [37.0, 23.0, 11.0], [53.0, 17.0, 29.0], [12.0, 71.0, 44.0], [81.0, 5.0, 63.0],
             [29.0, 48.0, 77.0], [66.0, 33.0, 8.0], [17.0, 59.0, 21.0]]


def particle(job):
    v, res, extra = job
    from gelparticles.runner import simulate
    from gelparticles.scene import Scene
    from gelparticles import analysis

    ov = [f"impact.velocity_ratio={v}", f"lattice.resolution={res}", "analysis.smoothing=0.33"] + list(extra)
    sc = Scene.from_toml(SCENE, ov)
    r = simulate(sc)
    s, f = r.smoothed_nd()
    d = r.summary()
    return {"kind": "particle", "velocity_nd": v, "resolution": res, "overrides": list(extra),
            "s": (s - r.touch_time_nd).tolist(), "f": f.tolist(), "n_peaks": d["n_peaks"],
            "classification": d["classification"], "steps": d["steps"], "wall_s": d["wall_time_s"],
            "energy_error": d["energy_error"], "restitution": d["restitution"], "particles": d["particles"],
            "poissons_ratio": d["poissons_ratio"], "status": d["status"],
            "peak_times_nd": d["peak_times_nd"], "peak_forces_nd": d["peak_forces_nd"],
            "_rule": analysis.PEAK_PROMINENCE}


def fe(job):
    v, cells, duration = job
    import axisym_fe
    from gelparticles import analysis

    out = axisym_fe.run(v, cells, duration_nd=duration)
    ok = bool(np.isfinite(out["f"]).all())
    row = {"kind": "fe", "velocity_nd": v, "cells": cells, "status": "completed" if ok else "failed",
           "steps": out["steps"], "wall_s": out["wall_s"], "energy_error": out["energy_error"],
           "restitution": out["restitution"], "nodes": out["nodes"], "h_min_over_R": out["h_min_over_R"]}
    if ok:
        s, f = analysis.smooth(out["s"], out["f"], 0.33)
        pk = analysis.find_force_peaks(s, f)
        row.update({"s": s.tolist(), "f": f.tolist(), "n_peaks": pk.count,
                    "classification": analysis.classify(s, f, window=0.33),
                    "peak_times_nd": pk.times.tolist(), "peak_forces_nd": pk.values.tolist()})
    return row


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--velocity-ratio", dest="velocity", default="0.26,0.8,1.5")
    p.add_argument("--resolution", default="8,12,16,24")
    p.add_argument("--fe-cells", default="16,24")
    p.add_argument("--orientations", type=int, default=8)
    p.add_argument("--seeds", type=int, default=4)
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="a scene override for every particle run (e.g. ground.contact=constraint)")
    p.add_argument("--json", required=True)
    a = p.parse_args(argv)
    from gelparticles.analysis import best_time_shift, relative_l2

    vs = [float(x) for x in a.velocity.split(",")]
    ress = [int(x) for x in a.resolution.split(",")]
    cells = [int(x) for x in a.fe_cells.split(",") if x]
    common = tuple(a.set)
    pjobs = [(v, r, common) for v in vs for r in sorted(ress, reverse=True)]
    pjobs += [(v, 12, (f"lattice.rotation={rot}",) + common) for v in vs for rot in ROTATIONS[1:a.orientations]]
    pjobs += [(v, 12, (f"lattice.seed={k}",) + common) for v in vs for k in range(1, a.seeds)]
    fjobs = [(v, c, 7.0 if v < 0.5 else 4.0) for v in vs if v <= 1.0 for c in sorted(cells, reverse=True)]
    with ProcessPoolExecutor(max_workers=a.workers) as ex:
        frows = list(ex.map(fe, fjobs))
        prows = list(ex.map(particle, pjobs))
    report = {"scene": str(SCENE.name), "smoothing_nd": 0.33, "overrides": list(common), "velocities": []}
    for v in vs:
        fes = [r for r in frows if r["velocity_nd"] == v and r["status"] == "completed"]
        base = [r for r in prows if r["velocity_nd"] == v and tuple(r["overrides"]) == common]
        ref_fe = max(fes, key=lambda r: r["cells"]) if fes else None
        ref_p = max(base, key=lambda r: r["resolution"])

        def l2(r, ref):
            if ref is None or r is ref:
                return None if ref is None else 0.0
            return relative_l2(np.asarray(ref["s"]), np.asarray(ref["f"]), np.asarray(r["s"]), np.asarray(r["f"]))

        def shift(r, ref):
            if ref is None or r is ref:
                return None, None
            return best_time_shift(np.asarray(ref["s"]), np.asarray(ref["f"]), np.asarray(r["s"]), np.asarray(r["f"]))
        rows = []
        for r in sorted(fes, key=lambda r: r["cells"]) + sorted(base, key=lambda r: r["resolution"]):
            fm_i = int(np.argmax(r["f"]))
            rows.append({k: r.get(k) for k in ("kind", "resolution", "cells", "n_peaks", "classification", "steps",
                                               "wall_s", "energy_error", "restitution", "particles", "nodes",
                                               "poissons_ratio", "peak_times_nd", "peak_forces_nd")}
                        | dict(zip(("time_shift_to_fe_nd", "l2_to_fe_shifted"), shift(r, ref_fe)))
                        | {"l2_to_fe": l2(r, ref_fe), "l2_to_finest_particle": l2(r, ref_p),
                           "f_max_nd": float(r["f"][fm_i]), "t_max_nd": float(r["s"][fm_i])})
        sets = {}
        for name, key in (("orientation", "lattice.rotation"), ("seed", "lattice.seed")):
            members = [r for r in prows if r["velocity_nd"] == v and r["resolution"] == 12
                       and (tuple(r["overrides"]) == common or r["overrides"][0].startswith(key))]
            if len(members) < 2:
                continue
            s0 = np.asarray(members[0]["s"])
            F = np.array([np.interp(s0, r["s"], r["f"], left=0, right=0) for r in members])
            mean = F.mean(axis=0)
            errs = [relative_l2(s0, mean, s0, f) for f in F]
            sets[name] = {"count": len(members), "worst_l2_to_mean": max(errs), "median_l2_to_mean": float(np.median(errs)),
                          "n_peaks": [r["n_peaks"] for r in members], "classification": [r["classification"] for r in members]}
        failed = [r["cells"] for r in frows if r["velocity_nd"] == v and r["status"] != "completed"]
        report["velocities"].append({"velocity_nd": v, "rows": rows, "sets": sets, "fe_failed_cells": failed})
    Path(a.json).parent.mkdir(parents=True, exist_ok=True)
    Path(a.json).write_text(json.dumps(report, indent=1))
    for blk in report["velocities"]:
        print(f"V/Vc = {blk['velocity_nd']}")
        for r in blk["rows"]:
            tag = f"FE {r['cells']}" if r["kind"] == "fe" else f"res {r['resolution']}"
            l2fe = "-" if r["l2_to_fe"] is None else f"{r['l2_to_fe']:.4f}"
            print(f"  {tag:8s} L2 to FE {l2fe:>7s}  to finest {r['l2_to_finest_particle'] if r['kind'] == 'fe' else round(r['l2_to_finest_particle'], 4)}"
                  f"  F_m {r['f_max_nd']:.3f} at {r['t_max_nd']:.2f}  peaks {r['n_peaks']} {r['classification']}  wall {r['wall_s']:.1f}")
        for name, st in blk["sets"].items():
            print(f"  {name}: worst {st['worst_l2_to_mean']:.4f} median {st['median_l2_to_mean']:.4f} peaks {st['n_peaks']}")


if __name__ == "__main__":
    main()
